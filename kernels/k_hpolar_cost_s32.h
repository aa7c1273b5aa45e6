/* k_hpolar_cost_s32.h - the histogram-to-cost transform of seed 5.2.1 and
 * figure 5.2, per cell of the h-polar map.
 *
 *   S = gamma * sum_k w_k bin_k / (sum_k bin_k + c)
 *   S <= 0:     cost = cost_unexplored + S (cost_unexplored - cost_min)
 *   0 < S < 1:  cost = cost_unexplored + S (cost_lethal - cost_unexplored)
 *   S >= 1:     cost = cost_lethal
 *   cost = max(cost, cost_min)
 * so S <= -1 gives cost_min, S = 0 (no evidence, or evidence that cancels)
 * cost_unexplored and S >= 1 cost_lethal.  c, in bin units, holds S near 0
 * while a cell has been seen only briefly (its bins sum to little next to c).
 *
 * Fixed point.  gw_q16[k] = gamma w_k in Q16 (|gw| <= 2^26), bins Q15.16
 * (k_hpolar.h), c_q16 Q15.16.  num = sum gw_k bin_k is Q32 in int64
 * (|num| <= 5 * 2^26 * 2^31 < 2^60), den = sum bin_k + c_q16 Q16 in int64
 * (< 6 * 2^31); S_q16 = num / den rounded to nearest, ties away from zero
 * (the magnitude by lrv_udiv_round_u64, whose num + den / 2 < 2^61 cannot
 * wrap), S = 0 when den = 0; clamped to [-65536, 65536] (lrv_clamp_s64).
 * Cost: v = cost_unexplored * 2^16 + S_q16 * (cost_unexplored - cost_min)
 * for S <= 0, + S_q16 * (cost_lethal - cost_unexplored) for S > 0 (both
 * >= 0 and < 2^25), cost = v / 2^16 rounded (lrv_rshift_round_s64).  One
 * choice beyond the figure: below S = 1 the cost is capped at
 * cost_lethal - 1, so a histogram is lethal exactly when S_q16 >= 65536
 * (cells with cost_lethal are never entered by the planners; rounding must
 * not make an uncertain cell lethal).
 *
 * Status: LRV_ERR_ARG for NULL, LRV_ERR_SIZE for dims out of
 * k_hpolar_dims_ok, LRV_ERR_RANGE for params outside their domain (below);
 * cost untouched on error.  No allocation; one pass. */
#ifndef K_HPOLAR_COST_S32_H
#define K_HPOLAR_COST_S32_H

#include <stdint.h>

#include "k_hpolar.h"

#define K_HPOLAR_COST_MAX_GW_Q16 (1 << 26)   /* |gamma w_k| <= 1024 */
#define K_HPOLAR_COST_MAX_C_Q16  (1 << 30)   /* c <= 16384 bin units */

typedef struct {
    int32_t gw_q16[K_HPOLAR_BINS];   /* gamma * w_k, Q16, |.| <= K_HPOLAR_COST_MAX_GW_Q16 */
    int32_t c_q16;                   /* c, Q15.16, 0..K_HPOLAR_COST_MAX_C_Q16 */
    uint8_t cost_min;                /* 0 < cost_min <= cost_unexplored < cost_lethal */
    uint8_t cost_unexplored;
    uint8_t cost_lethal;
    uint8_t reserved;                /* 0 */
} k_hpolar_cost_params_t;

/* The fixed-point params of gamma, w[5], c (bin units) and the three costs
 * (an init-time builder: gw and c rounded by lrv_round_f64_s32 of x 2^16).
 * LRV_ERR_ARG for NULL, LRV_ERR_RANGE for non-finite values, |gamma w_k| >
 * 1024, c outside 0..16384 or costs not 0 < min <= unexplored < lethal (p
 * untouched then). */
lrv_status_t k_hpolar_cost_params_init(k_hpolar_cost_params_t *p, double gamma, const double w[K_HPOLAR_BINS],
                                       double c, uint8_t cost_min, uint8_t cost_unexplored, uint8_t cost_lethal);

/* cost[i] of cells[i], i < dims.w * dims.h. */
lrv_status_t k_hpolar_cost_s32(const k_hpolar_cost_params_t *p, k_dims_t dims, const k_hpolar_cell_t *cells,
                               uint8_t *cost);

/* Float twin: S and the cost in double (from the same fixed-point params),
 * the cost rounded to nearest with the same cap; within 1 of the kernel
 * (S's rounding to Q16 can move a cost across a half).  Same errors. */
lrv_status_t k_hpolar_cost_s32_ref(const k_hpolar_cost_params_t *p, k_dims_t dims,
                                   const k_hpolar_cell_ref_t *cells, uint8_t *cost);

#endif
