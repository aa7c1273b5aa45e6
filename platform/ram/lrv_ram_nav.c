/* lrv_ram_nav.c - a minimal flight image of the navigation modules, linked
 * against the flight library only: scripts/ram.sh reads each module's state
 * and output sizes from its symbols (nm -S) and the whole image's .data and
 * .bss against lrv_ram_image.c's baseline (`make ram`).
 *
 * Each module's caller-owned state and output is one static here, named
 * g_<module>_state and g_<module>_out (g_<module>_in where the input holds
 * data rather than pointers); the modules keep no statics of their own, so
 * the image's .data + .bss beyond the baseline is the sum of these objects
 * (ram.sh prints the remainder, which should be the few bytes of libc and
 * libccd).  main initialises every module with its defaults and steps none:
 * the linker keeps their code, and a step needs live inputs. */
#include <stdint.h>
#include <string.h>

#include "controller.h"
#include "fastloop.h"
#include "hpolar.h"
#include "lrplan.h"
#include "srmap.h"
#include "srplan.h"
#include "ram/lrv_ram_rig.h"

fl_state_t g_fastloop_state;
fl_out_t g_fastloop_out;
sm_state_t g_srmap_state;
sm_out_t g_srmap_out;
hp_state_t g_hpolar_state;
hp_out_t g_hpolar_out;
lp_state_t g_lrplan_state;
lp_out_t g_lrplan_out;
sp_state_t g_srplan_state;
sp_out_t g_srplan_out;
ctl_state_t g_controller_state;
ctl_out_t g_controller_out;

int main(void)
{
    fl_cfg_t fc;
    sm_cfg_t mc;
    hp_cfg_t hc;
    lp_cfg_t lc;
    sp_cfg_t pc;
    ctl_cfg_t cc;
    fl_cfg_default(&fc);
    lrv_ram_rig(&fc.cam, 160, 120);
    sm_cfg_default(&mc);
    hp_cfg_default(&hc);
    lp_cfg_default(&lc);
    sp_cfg_default(&pc);
    ctl_cfg_default(&cc);
    if (fl_init(&g_fastloop_state, &fc) != LRV_OK) return 1;
    if (sm_init(&g_srmap_state, &mc) != LRV_OK) return 2;
    if (hp_init(&g_hpolar_state, &hc) != LRV_OK) return 3;
    if (lp_init(&g_lrplan_state, &lc) != LRV_OK) return 4;
    if (sp_init(&g_srplan_state, &pc) != LRV_OK) return 5;
    if (ctl_init(&g_controller_state, &cc) != LRV_OK) return 6;
    /* the outputs are written by the steps; touch them so they stay */
    memset(&g_fastloop_out, 0, sizeof g_fastloop_out);
    memset(&g_srmap_out, 0, sizeof g_srmap_out);
    memset(&g_hpolar_out, 0, sizeof g_hpolar_out);
    memset(&g_lrplan_out, 0, sizeof g_lrplan_out);
    memset(&g_srplan_out, 0, sizeof g_srplan_out);
    memset(&g_controller_out, 0, sizeof g_controller_out);
    return 0;
}
