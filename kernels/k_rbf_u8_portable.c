/* k_rbf_u8_portable.c - the portable C distance step of k_rbf_u8 and
 * k_rbf_row_u8 (k_rbf_u8_internal.h): four centres per pass share the
 * window's loads; gcc -O2 vectorises the loop (SSE2 on x86). */
#include "k_rbf_u8_internal.h"

/* Squared distances of one window to four consecutive centres.  Each term
 * is at most 255^2 and there are 300 non-zero ones: exact in uint32. */
static void dist4(const uint8_t *win, const uint8_t (*k)[K_RBF_DIM_PAD], uint32_t d2[4])
{
    uint32_t s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    const uint8_t *k0 = k[0], *k1 = k[1], *k2 = k[2], *k3 = k[3];
    int i;
    for (i = 0; i < K_RBF_DIM_PAD; i++) {
        int32_t x = win[i];
        int32_t a = x - k0[i], b = x - k1[i], c = x - k2[i], d = x - k3[i];
        s0 += (uint32_t)(a * a);
        s1 += (uint32_t)(b * b);
        s2 += (uint32_t)(c * c);
        s3 += (uint32_t)(d * d);
    }
    d2[0] = s0; d2[1] = s1; d2[2] = s2; d2[3] = s3;
}

void k_rbf_dist_portable(const k_rbf_model_t *m, const uint8_t win[K_RBF_DIM_PAD], uint32_t d2[K_RBF_CENTRES])
{
    int j;
    for (j = 0; j < K_RBF_CENTRES; j += 4)
        dist4(win, (const uint8_t (*)[K_RBF_DIM_PAD])m->centre[j], d2 + j);
}
