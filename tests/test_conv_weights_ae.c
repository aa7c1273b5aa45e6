/* test_conv_weights_ae.c - the convolutional auto-encoder (ae) extractor (weights/conv_ae.c,
 * weights/w0_conv_ae.c) against its golden vectors (tests/golden_conv_ae.h):
 * the suite of tests/lrv_conv_weights_suite.h. */
#include "conv_ae.h"
#include "golden_conv_ae.h"
#include "w0_conv_ae.h"

#define CW_NAME "ae"
#define CW_CONV lrv_conv_ae
#define CW_CONV_SIZE lrv_conv_ae_size
#define CW_CONV_SHA256 LRV_CONV_AE_SHA256
#define CW_W0 lrv_w0_conv_ae
#define CW_W0_SIZE lrv_w0_conv_ae_size
#define CW_W0_SHA256 LRV_W0_CONV_AE_SHA256

#include "lrv_conv_weights_suite.h"
