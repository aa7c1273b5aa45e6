/* test_conv_weights_sup.c - the supervised convnet (cnn) extractor (weights/conv_sup.c,
 * weights/w0_conv.c) against its golden vectors (tests/golden_conv_sup.h):
 * the suite of tests/lrv_conv_weights_suite.h. */
#include "conv_sup.h"
#include "golden_conv_sup.h"
#include "w0_conv.h"

#define CW_NAME "cnn"
#define CW_CONV lrv_conv_sup
#define CW_CONV_SIZE lrv_conv_sup_size
#define CW_CONV_SHA256 LRV_CONV_SUP_SHA256
#define CW_W0 lrv_w0_conv
#define CW_W0_SIZE lrv_w0_conv_size
#define CW_W0_SHA256 LRV_W0_CONV_SHA256

#include "lrv_conv_weights_suite.h"
