/* lrv_ram_image.c - a minimal flight image of one eye's long-range slow loop,
 * linked against the flight library only, so `size` on it gives the slow
 * loop's static RAM (scripts/ram.sh, `make ram`).
 *
 * The state and output the slow loop needs are the image's only statics
 * (caller-owned, as src/slowloop.h says); with LRV_RAM_BASELINE defined the
 * same main holds none of them and never calls the slow loop, so the
 * difference between the two images is what the slow loop costs: its state,
 * its output, and every .data/.bss/.rodata object of the kernels, modules
 * and weights it pulls in.  Frame buffers are not counted (they are the
 * transport's), except one stereo pair the image itself needs to run a frame.
 *
 * It runs one frame of mid-grey (not supervised: too few stereo points) so
 * the linker keeps every path of sl_step, and returns 0 only if that frame
 * went through as it should. */
#include <stdint.h>
#include <string.h>

#ifndef LRV_RAM_BASELINE
#include "conv_sup.h"
#include "slowloop.h"
#include "w0_conv.h"
#include "ram/lrv_ram_rig.h"

#define W 512
#define H 384

static sl_state_t g_eye;
static sl_out_t g_out;
static uint8_t g_pair[2][W * H * 3];

int main(void)
{
    sl_cfg_t cfg;
    sl_cfg_default(&cfg);
    lrv_ram_rig(&cfg.sup.cam, W, H);
    cfg.features = SL_FEATURES_CONV;
    cfg.conv = &lrv_conv_sup;
    cfg.w0 = &lrv_w0_conv;
    if (sl_init(&g_eye, &cfg) != LRV_OK) return 1;
    memset(g_pair, 128, sizeof g_pair);
    const sl_in_t in = { .stamp = { 1, 0, 0 }, .width = W, .height = H, .left_rgb = g_pair[0], .right_rgb = g_pair[1] };
    if (sl_step(&g_eye, &in, &g_out) != LRV_OK) return 2;
    return g_out.supervised ? 3 : 0;
}
#else
int main(void)
{
    return 0;
}
#endif
