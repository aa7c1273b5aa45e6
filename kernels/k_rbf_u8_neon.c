/* k_rbf_u8_neon.c - the NEON path of the distances of k_rbf_u8 and
 * k_rbf_row_u8 for aarch64 (see k_rbf_u8_internal.h): widening absolute
 * byte differences (vabdl_u8, <= 255) squared and accumulated in uint32
 * lanes (vmlal_u16, each lane <= 40 * 255^2), four centres per pass sharing
 * the window's loads.  Built for aarch64 only (Makefile, FLIGHT_SRC). */
#include "k_rbf_u8_internal.h"

#include "lrv_simd.h"
#if !LRV_BUILD_NEON
#error "k_rbf_u8_neon.c is built for aarch64 only (Makefile: FLIGHT_SRC)"
#endif
#include <arm_neon.h>

#if K_RBF_DIM_PAD % 16 != 0 || K_RBF_CENTRES % 4 != 0
#error "k_rbf_u8_neon.c assumes 16-byte chunks and centres in fours"
#endif

static inline uint32x4_t acc16(uint32x4_t a, uint8x16_t w, const uint8_t *c)
{
    const uint8x16_t cv = vld1q_u8(c);
    const uint16x8_t lo = vabdl_u8(vget_low_u8(w), vget_low_u8(cv));
    const uint16x8_t hi = vabdl_high_u8(w, cv);
    a = vmlal_u16(a, vget_low_u16(lo), vget_low_u16(lo));
    a = vmlal_high_u16(a, lo, lo);
    a = vmlal_u16(a, vget_low_u16(hi), vget_low_u16(hi));
    return vmlal_high_u16(a, hi, hi);
}

void k_rbf_dist_neon(const k_rbf_model_t *m, const uint8_t win[K_RBF_DIM_PAD], uint32_t d2[K_RBF_CENTRES])
{
    int j, k;
    for (j = 0; j < K_RBF_CENTRES; j += 4) {
        uint32x4_t a0 = vdupq_n_u32(0), a1 = a0, a2 = a0, a3 = a0;
        for (k = 0; k < K_RBF_DIM_PAD; k += 16) {
            const uint8x16_t w = vld1q_u8(win + k);
            a0 = acc16(a0, w, m->centre[j] + k);
            a1 = acc16(a1, w, m->centre[j + 1] + k);
            a2 = acc16(a2, w, m->centre[j + 2] + k);
            a3 = acc16(a3, w, m->centre[j + 3] + k);
        }
        d2[j] = vaddvq_u32(a0);
        d2[j + 1] = vaddvq_u32(a1);
        d2[j + 2] = vaddvq_u32(a2);
        d2[j + 3] = vaddvq_u32(a3);
    }
}

