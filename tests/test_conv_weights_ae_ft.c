/* test_conv_weights_ae_ft.c - the fine-tuned auto-encoder (ae-ft) extractor (weights/conv_ae_ft.c,
 * weights/w0_conv_ae_ft.c) against its golden vectors (tests/golden_conv_ae_ft.h):
 * the suite of tests/lrv_conv_weights_suite.h. */
#include "conv_ae_ft.h"
#include "golden_conv_ae_ft.h"
#include "w0_conv_ae_ft.h"

#define CW_NAME "ae-ft"
#define CW_CONV lrv_conv_ae_ft
#define CW_CONV_SIZE lrv_conv_ae_ft_size
#define CW_CONV_SHA256 LRV_CONV_AE_FT_SHA256
#define CW_W0 lrv_w0_conv_ae_ft
#define CW_W0_SIZE lrv_w0_conv_ae_ft_size
#define CW_W0_SHA256 LRV_W0_CONV_AE_FT_SHA256

#include "lrv_conv_weights_suite.h"
