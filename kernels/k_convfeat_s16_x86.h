/* k_convfeat_s16_x86.h - internal: the body of the SSE2 and AVX2 paths of
 * k_convfeat_s16 (see k_convfeat_s16_internal.h), a template included once
 * by k_convfeat_s16_sse2.c and once by k_convfeat_s16_avx2.c after they
 * include k_convfeat_s16_internal.h and define the vector type and its
 * operations:
 *   CF_V, CF_N (int16 lanes), CF_TGT (function attribute), CF_SUFFIX(name),
 *   CF_LOADU(p), CF_ADD32, CF_SUB32, CF_XOR, CF_SRAI32(v, n), CF_SRL32(v, cnt),
 *   CF_MADD, CF_UNPACKLO16, CF_UNPACKHI16, CF_UNPACKLO32, CF_SHUF32(v, imm),
 *   CF_MAX32, CF_PACKS32, CF_MIN16, CF_MAX16, CF_SET1_32, CF_SET1_16,
 *   CF_STORE_POOL(dst, v) (the pooled values of one block, see below),
 *   CF_STOREU(p, v), CF_NARROW_LAYER2 (layer 2 of a row narrower than one
 *   block: the next narrower path).
 *
 * Lanes.  pmaddwd of the unpacked pairs (s[x + l], s[x + l + 1]) gives
 * columns l = 0..3 in the low vector and 4..7 in the high one, per 128 bits
 * (AVX2: low 0..3 | 8..11, high 4..7 | 12..15): each 128-bit part of
 * each vector is one pool of 4.  Packing the low and high vectors with
 * packssdw gives the columns back in order.
 *
 * Blocks of CF_N columns; the last block of a row is moved back to end at
 * the row's end and overlaps the one before (it writes the same values), so
 * no scalar tail is needed when the row has at least one block. */

#define CF_INL static inline __attribute__((always_inline)) CF_TGT

/* (a, b) as the int16 pair of every int32 lane, a low. */
CF_INL CF_V CF_SUFFIX(pair)(int a, int b)
{
    return CF_SET1_32((int32_t)((uint32_t)(uint16_t)(int16_t)a | ((uint32_t)(uint16_t)(int16_t)b << 16)));
}

/* sign(a) * ((|a| + rnd) >> shift): lrv_rshift_round_s32 for |a| < 2^31. */
CF_INL CF_V CF_SUFFIX(requant)(CF_V a, CF_V rnd, __m128i cnt)
{
    const CF_V sg = CF_SRAI32(a, 31);
    CF_V m = CF_SUB32(CF_XOR(a, sg), sg);
    m = CF_SRL32(CF_ADD32(m, rnd), cnt);
    return CF_SUB32(CF_XOR(m, sg), sg);
}

/* every int32 lane of a 128-bit part: the max of that part's four */
CF_INL CF_V CF_SUFFIX(hmax4)(CF_V v)
{
    v = CF_MAX32(v, CF_SHUF32(v, 0x4e));
    return CF_MAX32(v, CF_SHUF32(v, 0xb1));
}

CF_INL CF_V CF_SUFFIX(clamp16)(CF_V v)
{
    return CF_MIN16(CF_MAX16(v, CF_SET1_16(-K_CONVFEAT_ONE)), CF_SET1_16(K_CONVFEAT_ONE));
}

CF_TGT void CF_SUFFIX(k_convfeat_layer1)(const k_convfeat_weights_t *w, int row_w, const int16_t *yuv,
                                         int16_t *pooled)
{
    const int pw = K_CONVFEAT_POOLED_W(row_w);
    const int nl1 = K_CONVFEAT_POOL * pw;       /* >= 20 >= CF_N for row_w >= 25 */
    const int shift = w->w1_frac - 4;
    const CF_V rnd = CF_SET1_32(shift > 0 ? INT32_C(1) << (shift - 1) : 0);
    const __m128i cnt = _mm_cvtsi32_si128(shift);
    int m, r, i, x;
    for (m = 0; m < K_CONVFEAT_MAPS1; m++) {
        const int16_t *plane = yuv + (size_t)K_CONVFEAT_MAP_CHANNEL(m) * K_CONVFEAT_IN_H * (size_t)row_w;
        const CF_V bias = CF_SET1_32(w->b1[m]);
        CF_V kp[K_CONVFEAT_K1_H][3];
        for (i = 0; i < K_CONVFEAT_K1_H; i++) {
            kp[i][0] = CF_SUFFIX(pair)(w->w1[m][i][0], w->w1[m][i][1]);
            kp[i][1] = CF_SUFFIX(pair)(w->w1[m][i][2], w->w1[m][i][3]);
            kp[i][2] = CF_SUFFIX(pair)(w->w1[m][i][4], w->w1[m][i][5]);
        }
        for (r = 0; r < K_CONVFEAT_L1_H; r++) {
            const int16_t *src = plane + (size_t)r * (size_t)row_w;
            int16_t *dst = pooled + ((size_t)m * K_CONVFEAT_L1_H + (size_t)r) * (size_t)pw;
            for (x = 0; x < nl1; x += CF_N) {
                CF_V lo = bias, hi = bias, u;
                if (x + CF_N > nl1)
                    x = nl1 - CF_N;             /* a multiple of 4: the pools stay aligned */
                for (i = 0; i < K_CONVFEAT_K1_H; i++) {
                    const int16_t *s = src + (size_t)i * (size_t)row_w + (size_t)x;
                    const CF_V s0 = CF_LOADU(s), s1 = CF_LOADU(s + 1), s2 = CF_LOADU(s + 2);
                    const CF_V s3 = CF_LOADU(s + 3), s4 = CF_LOADU(s + 4), s5 = CF_LOADU(s + 5);
                    lo = CF_ADD32(lo, CF_MADD(CF_UNPACKLO16(s0, s1), kp[i][0]));
                    hi = CF_ADD32(hi, CF_MADD(CF_UNPACKHI16(s0, s1), kp[i][0]));
                    lo = CF_ADD32(lo, CF_MADD(CF_UNPACKLO16(s2, s3), kp[i][1]));
                    hi = CF_ADD32(hi, CF_MADD(CF_UNPACKHI16(s2, s3), kp[i][1]));
                    lo = CF_ADD32(lo, CF_MADD(CF_UNPACKLO16(s4, s5), kp[i][2]));
                    hi = CF_ADD32(hi, CF_MADD(CF_UNPACKHI16(s4, s5), kp[i][2]));
                }
                /* per 128 bits: [pool of lo, pool of hi, same again] */
                u = CF_UNPACKLO32(CF_SUFFIX(hmax4)(lo), CF_SUFFIX(hmax4)(hi));
                u = CF_SUFFIX(requant)(u, rnd, cnt);
                u = CF_SUFFIX(clamp16)(CF_PACKS32(u, u));
                CF_STORE_POOL(dst + x / K_CONVFEAT_POOL, u);
            }
        }
    }
}

CF_TGT void CF_SUFFIX(k_convfeat_layer2)(const k_convfeat_weights_t *w, int pw, int n, const int16_t *pooled,
                                         int16_t *features)
{
    const int shift = w->w2_frac;
    const CF_V rnd = CF_SET1_32(shift > 0 ? INT32_C(1) << (shift - 1) : 0);
    const __m128i cnt = _mm_cvtsi32_si128(shift);
    int first[K_CONVFEAT_FEATURES + 1];
    int o, t, i, c, l;
    if (n < CF_N) {                             /* narrower than one block */
        CF_NARROW_LAYER2(w, pw, n, pooled, features);
        return;
    }
    k_convfeat_out_runs(first);
    for (o = 0; o < K_CONVFEAT_FEATURES; o++) {
        const int t0 = first[o], nk = first[o + 1] - first[o];   /* 3 or 4 */
        const CF_V bias = CF_SET1_32(w->b2[o]);
        const int16_t *pl[K_CONVFEAT_MAX_IN2];
        CF_V kp[K_CONVFEAT_MAX_IN2][K_CONVFEAT_K2_H][3];
        for (t = 0; t < nk; t++) {
            const int8_t (*k)[K_CONVFEAT_K2_W] = w->w2[t0 + t];
            pl[t] = pooled + (size_t)k_convfeat_table[t0 + t][0] * K_CONVFEAT_L1_H * (size_t)pw;
            for (i = 0; i < K_CONVFEAT_K2_H; i++) {
                kp[t][i][0] = CF_SUFFIX(pair)(k[i][0], k[i][1]);
                kp[t][i][1] = CF_SUFFIX(pair)(k[i][2], k[i][3]);
                kp[t][i][2] = CF_SUFFIX(pair)(k[i][4], 0);
            }
        }
        for (c = 0; c < n; c += CF_N) {
            CF_V lo = bias, hi = bias, q;
            int16_t out[CF_N];
            if (c + CF_N > n)
                c = n - CF_N;
            for (t = 0; t < nk; t++)
                for (i = 0; i < K_CONVFEAT_K2_H; i++) {
                    const int16_t *s = pl[t] + (size_t)i * (size_t)pw + (size_t)c;
                    const CF_V s0 = CF_LOADU(s), s1 = CF_LOADU(s + 1), s2 = CF_LOADU(s + 2);
                    const CF_V s3 = CF_LOADU(s + 3), s4 = CF_LOADU(s + 4);
                    lo = CF_ADD32(lo, CF_MADD(CF_UNPACKLO16(s0, s1), kp[t][i][0]));
                    hi = CF_ADD32(hi, CF_MADD(CF_UNPACKHI16(s0, s1), kp[t][i][0]));
                    lo = CF_ADD32(lo, CF_MADD(CF_UNPACKLO16(s2, s3), kp[t][i][1]));
                    hi = CF_ADD32(hi, CF_MADD(CF_UNPACKHI16(s2, s3), kp[t][i][1]));
                    lo = CF_ADD32(lo, CF_MADD(CF_UNPACKLO16(s4, s4), kp[t][i][2]));
                    hi = CF_ADD32(hi, CF_MADD(CF_UNPACKHI16(s4, s4), kp[t][i][2]));
                }
            q = CF_PACKS32(CF_SUFFIX(requant)(lo, rnd, cnt), CF_SUFFIX(requant)(hi, rnd, cnt));
            CF_STOREU(out, CF_SUFFIX(clamp16)(q));
            for (l = 0; l < CF_N; l++)
                features[(size_t)(c + l) * K_CONVFEAT_FEATURES + (size_t)o] = out[l];
        }
    }
}

#undef CF_INL
