/* test_conv_weights_drlim.c - the DrLIM (drlim) extractor (weights/conv_drlim.c,
 * weights/w0_conv_drlim.c) against its golden vectors (tests/golden_conv_drlim.h):
 * the suite of tests/lrv_conv_weights_suite.h. */
#include "conv_drlim.h"
#include "golden_conv_drlim.h"
#include "w0_conv_drlim.h"

#define CW_NAME "drlim"
#define CW_CONV lrv_conv_drlim
#define CW_CONV_SIZE lrv_conv_drlim_size
#define CW_CONV_SHA256 LRV_CONV_DRLIM_SHA256
#define CW_W0 lrv_w0_conv_drlim
#define CW_W0_SIZE lrv_w0_conv_drlim_size
#define CW_W0_SHA256 LRV_W0_CONV_DRLIM_SHA256

#include "lrv_conv_weights_suite.h"
