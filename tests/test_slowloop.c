/* test_slowloop.c - the long-range slow loop (src/slowloop.h) end to end on
 * ray-cast synthetic stereo (flat textured ground with a box obstacle, the
 * box scene of tests/lrv_test_scene.h), on frames the
 * supervisor cannot label, and on adversarial images. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "lrv_heap_guard.h"
#include "lrv_test_maps.h"
#include "lrv_test_scene.h"
#include "slowloop.h"

#define W 512
#define H 384

static sl_state_t g_s;
static sl_out_t g_out;
static uint8_t g_l[W * H * 3], g_r[W * H * 3];      /* box scene */
static uint8_t g_nl[W * H * 3], g_nr[W * H * 3];    /* scratch pair for bad frames */
static k_convfeat_weights_t g_conv;
static k_rbf_model_t g_rbf;
static k_logreg_weights_t g_w0;
static int g_rendered;

/* ---- deterministic random ----------------------------------------------- */

static uint32_t g_rng;
static uint32_t rnd(void)
{
    uint32_t x = g_rng;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return g_rng = x;
}
static int rnd_range(int lo, int hi) { return lo + (int)(rnd() % (uint32_t)(hi - lo + 1)); }

/* ---- the rig and the box scene (lrv_test_scene.h) ----------------------- */

static void test_cam(sup_cam_t *c) { lrv_test_rig_cam(c); }



/* The box scene of lrv_test_scene.h, both eyes. */
static void render_box(void)
{
    if (g_rendered) return;
    sup_cam_t cam;
    test_cam(&cam);
    for (int eye = 0; eye < 2; eye++) {
        uint8_t *img = eye ? g_r : g_l;
        double c[3];
        lrv_test_eye_centre(&cam, eye, c);
        for (int v = 0; v < H; v++)
            for (int u = 0; u < W; u++) lrv_test_box_pixel(&cam, c, u, v, &img[3 * (v * W + u)]);
    }
    g_rendered = 1;
}

/* ---- weights -------------------------------------------------------------- */

static void make_conv(void)
{
    /* zero-mean layer-1 kernels (texture, not brightness: the contrast-
     * normalised Y is about 1 everywhere), taps +-0.5; layer 2 +-0.25 */
    g_rng = 0x1234567u;
    memset(&g_conv, 0, sizeof g_conv);
    g_conv.w1_frac = 7;
    g_conv.w2_frac = 7;
    for (int m = 0; m < K_CONVFEAT_MAPS1; m++) {
        int sum = 0;
        for (int r = 0; r < K_CONVFEAT_K1_H; r++)
            for (int c = 0; c < K_CONVFEAT_K1_W; c++) {
                g_conv.w1[m][r][c] = (int8_t)rnd_range(-63, 63);
                sum += g_conv.w1[m][r][c];
            }
        /* spread -sum over the taps so the kernel sums to 0 exactly */
        for (int i = 0; sum != 0 && i < 4 * 42; i++) {
            int8_t *t = &g_conv.w1[m][(i % 42) / 6][i % 6];
            if (sum > 0 && *t > -63) { (*t)--; sum--; }
            else if (sum < 0 && *t < 63) { (*t)++; sum++; }
        }
    }
    for (int k = 0; k < K_CONVFEAT_KERNELS2; k++)
        for (int r = 0; r < K_CONVFEAT_K2_H; r++)
            for (int c = 0; c < K_CONVFEAT_K2_W; c++) g_conv.w2[k][r][c] = (int8_t)rnd_range(-32, 31);
    for (int o = 0; o < K_CONVFEAT_FEATURES; o++) g_conv.b2[o] = rnd_range(-4096, 4096) * 128;
}

static void make_rbf(void)
{
    static uint8_t centres[K_RBF_CENTRES][K_RBF_DIM];
    uint32_t beta[K_RBF_CENTRES];
    g_rng = 0xabcdef1u;
    for (int j = 0; j < K_RBF_CENTRES; j++) {
        for (int i = 0; i < K_RBF_DIM; i++) centres[j][i] = (uint8_t)(i < 100 ? rnd_range(60, 200) : 128);
        beta[j] = 4295u * (uint32_t)rnd_range(2, 20);   /* 2e-6 .. 2e-5 */
    }
    assert_int_equal(k_rbf_model_init(centres, beta, &g_rbf), LRV_OK);
}

static void make_w0(int small)
{
    memset(&g_w0, 0, sizeof g_w0);
    if (!small) return;
    g_rng = 0x5eed5u;
    for (int c = 0; c < K_LOGREG_CLASSES; c++) {
        for (int j = 0; j < K_LOGREG_FEATURES; j++) g_w0.w[c][j] = rnd_range(-(1 << 20), 1 << 20);
        g_w0.b[c] = rnd_range(-(1 << 20), 1 << 20);
    }
}

static void cfg_for(sl_cfg_t *cfg, int features)
{
    sl_cfg_default(cfg);
    test_cam(&cfg->sup.cam);
    cfg->features = features;
    cfg->conv = &g_conv;
    cfg->rbf = &g_rbf;
    cfg->w0 = &g_w0;
}

static void init_with(const sl_cfg_t *cfg)
{
    assert_int_equal(sl_init(&g_s, cfg), LRV_OK);
}

/* Capture times of the frames step() feeds: 2 Hz from 1 s, so the default
 * 10 s lifetime is the seed's 20 frames and the 5 s plane hold 10 frames. */
#define FRAME_NS INT64_C(500000000)
static int64_t g_t_ns;

static lrv_status_t step(const uint8_t *l, const uint8_t *r)
{
    sl_in_t in = { { 0, 0, 0 }, { 0, { 0, 0, 0 }, { 0, 0, 0 }, 0 }, W, H, l, r, NULL, NULL };
    if (g_s.ready && g_s.frame == 0) g_t_ns = INT64_C(1000000000);
    in.stamp.t_ns = g_t_ns;
    in.stamp.seq = (uint32_t)g_s.frame;
    in.pose.t_ns = g_t_ns;
    in.pose.pos_m[0] = 0.25 * (double)g_s.frame;
    in.pose.valid = 1;
    const lrv_status_t st = sl_step(&g_s, &in, &g_out);
    if (st == LRV_OK) g_t_ns += FRAME_NS;
    return st;
}

/* Copies of the state's weights and samples (the accessors copy out). */
static const k_logreg_weights_t *weights(void)
{
    static k_logreg_weights_t w;
    assert_int_equal(sl_weights_copy(&g_s, &w), LRV_OK);
    return &w;
}

static const sl_sample_t *sample(int c, int i)
{
    static sl_sample_t sm[4];
    static int k;
    k = (k + 1) & 3;
    if (sl_ring_sample_copy(&g_s, c, i, &sm[k]) != LRV_OK) return NULL;
    return &sm[k];
}

/* The frame number a sample was added at, from its capture time. */
static int sample_frame(const sl_sample_t *sm)
{
    return (int)((sm->t_ns - INT64_C(1000000000)) / FRAME_NS);
}

static void weights_bounded(void)
{
    const k_logreg_weights_t *w = weights();
    assert_non_null(w);
    for (int c = 0; c < K_LOGREG_CLASSES; c++) {
        for (int j = 0; j < K_LOGREG_FEATURES; j++)
            assert_true(w->w[c][j] >= -K_LOGREG_W_MAX && w->w[c][j] <= K_LOGREG_W_MAX);
        assert_true(w->b[c] >= -K_LOGREG_W_MAX && w->b[c] <= K_LOGREG_W_MAX);
    }
}

/* Output invariants of any frame with a pyramid. */
static void check_points(void)
{
    const int n_tab = g_s.pyr_out.n_windows;
    const pyr_window_t *win = g_s.pyr_out.win;
    assert_int_equal(g_s.pyr_out.n_rows, PYR_ROWS);
    /* the window count from the rows' widths (pyramid.h: max(0, (W_k - 5) / 4 - 4)) */
    int expect = 0;
    for (int k = 0; k < PYR_ROWS; k++) {
        const int w = g_s.pyr_out.rows[k].width;
        const int nk = (w - 5) / 4 - 4;
        expect += nk > 0 ? nk : 0;
    }
    assert_int_equal(g_out.n_points, expect);
    assert_int_equal(g_out.n_points, n_tab);
    const k_plane_t *p = &g_out.plane;
    for (int i = 0; i < g_out.n_points; i++) {
        const sl_point_t *o = &g_out.pts[i];
        assert_true(lrv_class_valid(o->cls));
        const int lethal = lrv_class_lethal(o->cls) == 1;
        assert_int_equal(o->used_ground, lethal);
        const float *g = lethal ? win[i].ground : win[i].centre;
        assert_memory_equal(o->xyz, g, sizeof o->xyz);
        const double dist = p->n[0] * o->xyz[0] + p->n[1] * o->xyz[1] + p->n[2] * o->xyz[2] + p->d;
        const double range = sqrt((double)o->xyz[0] * o->xyz[0] + (double)o->xyz[1] * o->xyz[1]);
        assert_true(fabs(dist) < 1e-3 + 2e-6 * range);
        assert_true(range <= g_s.cfg.pyr.far_m * 1.01 + 2.0);
        /* argmax of the likelihoods, ties to the lower class */
        int b = 0;
        for (int c = 1; c < 5; c++)
            if (o->p_uq0_16[c] > o->p_uq0_16[b]) b = c;
        assert_int_equal(o->cls, b);
        assert_int_equal(o->row, win[i].row);
        assert_int_equal(o->col, win[i].col);
    }
}

/* ---- tests ------------------------------------------------------------------ */

/* Frame 0 on the box: every labelled on-image window is one sample of its
 * class's buffer, in window order, with its features, label, p and frame. */
static void test_sl_samples_enter_buffers(void **state)
{
    (void)state;
    render_box();
    make_conv();
    make_w0(0);
    sl_cfg_t cfg;
    cfg_for(&cfg, SL_FEATURES_CONV);
    init_with(&cfg);
    lrv_heap_guard_arm();
    assert_int_equal(step(g_l, g_r), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    assert_true(g_out.supervised);
    assert_int_equal(g_out.frame, 0);
    assert_int_equal(g_out.plane_source, SL_PLANE_FITTED);
    assert_int_equal(g_out.pyr_status, LRV_OK);
    /* the output carries the input's stamp and pose */
    assert_true(g_out.stamp.t_ns == INT64_C(1000000000) && g_out.stamp.seq == 0);
    assert_true(g_out.pose.valid == 1 && g_out.pose.t_ns == g_out.stamp.t_ns);
    assert_true(g_out.trained);
    check_points();
    const int n_tab = g_s.pyr_out.n_windows;
    const pyr_window_t *win = g_s.pyr_out.win;
    /* the test's own labels for the same rectangles (capped like the module) */
    static sup_rect_t rect[SL_MAX_POINTS];
    static sup_label_t lab[SL_MAX_POINTS];
    for (int i = 0; i < n_tab; i++) {
        rect[i] = win[i].rect;
        if (rect[i].w > K_GAUSS_MAX_TAPS) { rect[i].x = (int16_t)(rect[i].x + (rect[i].w - 255) / 2); rect[i].w = 255; }
        if (rect[i].h > K_GAUSS_MAX_TAPS) { rect[i].y = (int16_t)(rect[i].y + (rect[i].h - 255) / 2); rect[i].h = 255; }
    }
    assert_int_equal(sup_label_windows(&g_s.sup, rect, n_tab, lab), LRV_OK);
    /* the features of each window are the conv kernel's on its row */
    static int16_t feat[PYR_MAX_ROW_WINDOWS * 100];
    static int16_t scratch[K_CONVFEAT_S16_BUFFER_SIZE(PYR_MAX_W) / sizeof(int16_t)];
    k_ctx_t kctx;
    assert_int_equal(k_ctx_init(&kctx, scratch, sizeof scratch), LRV_OK);
    for (int k = 0; k < PYR_ROWS; k++) {
        int32_t n_out = 0;
        const pyr_row_t *row = &g_s.pyr_out.rows[k];
        const int w = row->width;
        const int16_t *yuv = g_s.pyr_out.yuv[k];
        if (row->n_windows == 0) continue;
        assert_int_equal(k_convfeat_s16(&kctx, &g_conv, (k_dims_t){ w, PYR_ROW_H }, yuv, feat, &n_out), LRV_OK);
        assert_int_equal(n_out, row->n_windows);
        assert_memory_equal(feat, g_s.feat[row->first_window], (size_t)n_out * 100 * sizeof(int16_t));
    }
    int seen[LRV_CLASSES] = { 0 }, labelled = 0, lethal = 0, beyond = 0;
    assert_true(cfg.label_max_range_m == 15.0f);
    for (int i = 0; i < n_tab; i++) {
        const int c = lab[i].cls;
        assert_int_equal(g_out.pts[i].label, c);
        if (c == LRV_CLASS_NONE) continue;
        labelled++;
        if (win[i].flags & PYR_WIN_OFF_IMAGE) continue;
        /* windows whose centre ground point is beyond 15 m (or off the plane) give no sample */
        const float x = win[i].centre[0], y = win[i].centre[1];
        if ((win[i].flags & (PYR_WIN_CENTRE_NO_GROUND | PYR_WIN_CENTRE_FAR)) || !(x * x + y * y <= 225.0f)) {
            beyond++;
            continue;
        }
        lethal += lrv_class_lethal(c) == 1;
        const sl_sample_t *sm = sample(c, seen[c]++);
        assert_non_null(sm);
        assert_int_equal(sm->label, c);
        assert_int_equal(sample_frame(sm), 0);
        assert_memory_equal(sm->p_uq1_15, lab[i].p_uq1_15, sizeof sm->p_uq1_15);
        assert_memory_equal(sm->x, g_s.feat[i], sizeof sm->x);
        const uint32_t t = c == LRV_CLASS_GROUND     ? 2u * lab[i].g_uq1_15
                         : c == LRV_CLASS_OBSTACLE   ? 2u * lab[i].o_uq1_15
                                                     : 65536u;
        assert_int_equal(sm->t_uq1_16, t);
    }
    assert_int_equal(g_out.n_labelled, labelled);
    int total = 0;
    for (int c = 0; c < LRV_CLASSES; c++) {
        assert_int_equal(sl_ring_count(&g_s, c), seen[c]);
        assert_int_equal(g_out.n_added[c], seen[c]);
        assert_int_equal(g_out.n_live[c], seen[c]);
        assert_null(sample(c, seen[c]));
        total += seen[c];
    }
    print_message("box frame 0: %d windows, %d labelled (%d beyond 15 m), samples sg %d g %d f %d o %d so %d "
                  "(%d lethal)\n", n_tab, labelled, beyond, seen[0], seen[1], seen[2], seen[3], seen[4], lethal);
    assert_true(beyond > 0);
    assert_true(seen[LRV_CLASS_SUPER_GROUND] + seen[LRV_CLASS_GROUND] >= 10);
    assert_true(lethal >= 2);
    assert_int_equal(g_out.conf_samples, total);
    assert_int_equal(g_out.conf_frame, 0);
    assert_true(g_out.conf_t_ns == INT64_C(1000000000));
    /* bad arguments of the accessors */
    sl_sample_t sm;
    assert_int_equal(sl_ring_count(&g_s, -1), -1);
    assert_int_equal(sl_ring_count(&g_s, LRV_CLASSES), -1);
    assert_int_equal(sl_ring_sample_copy(&g_s, 1, -1, &sm), LRV_ERR_RANGE);
    assert_int_equal(sl_ring_sample_copy(&g_s, LRV_CLASSES, 0, &sm), LRV_ERR_RANGE);
    assert_int_equal(sl_ring_sample_copy(&g_s, 1, 0, NULL), LRV_ERR_ARG);
}

/* Samples added from the frame captured at t live through every frame
 * captured before t + 10 s (19 frames later at 2 Hz) and are gone at
 * t + 10 s; unsupervised frames train nothing but are classified. */
static void test_sl_expiry_exact(void **state)
{
    (void)state;
    render_box();
    make_conv();
    make_w0(0);
    sl_cfg_t cfg;
    cfg_for(&cfg, SL_FEATURES_CONV);
    init_with(&cfg);
    memset(g_nl, 128, sizeof g_nl);   /* a featureless grey pair: no stereo, no supervision */
    int added0 = 0, added1 = 0;
    assert_int_equal(step(g_l, g_r), LRV_OK);
    for (int c = 0; c < 5; c++) added0 += g_out.n_added[c];
    assert_int_equal(step(g_l, g_r), LRV_OK);
    for (int c = 0; c < 5; c++) added1 += g_out.n_added[c];
    assert_true(added0 > 0 && added1 > 0);
    static k_logreg_weights_t w_before;
    w_before = *weights();
    for (int f = 2; f <= 22; f++) {
        lrv_heap_guard_arm();
        assert_int_equal(step(g_nl, g_nl), LRV_OK);
        assert_int_equal(lrv_heap_guard_disarm(), 0);
        assert_int_equal(g_out.frame, f);
        assert_false(g_out.supervised);
        assert_false(g_out.trained);
        assert_int_equal(g_out.conf_samples, 0);
        assert_int_equal(g_out.conf_frame, 1);
        assert_int_equal(g_out.plane_source, (f - 1) * FRAME_NS <= cfg.plane_hold_ns ? SL_PLANE_HELD : SL_PLANE_DEFAULT);
        assert_memory_equal(weights(), &w_before, sizeof w_before);
        assert_true(g_out.n_points > 0);   /* still classified */
        check_points();
        int live = 0;
        for (int c = 0; c < 5; c++) live += g_out.n_live[c];
        if (f < 20) {
            assert_int_equal(live, added0 + added1);
            assert_int_equal(g_out.n_expired, 0);
        } else if (f == 20) {
            assert_int_equal(live, added1);
            assert_int_equal(g_out.n_expired, added0);
        } else if (f == 21) {
            assert_int_equal(live, 0);
            assert_int_equal(g_out.n_expired, added1);
        } else {
            assert_int_equal(live, 0);
            assert_int_equal(g_out.n_expired, 0);
        }
    }
}

/* A full buffer drops its oldest sample for each new one. */
static void test_sl_ring_cap(void **state)
{
    (void)state;
    render_box();
    make_conv();
    make_w0(0);
    sl_cfg_t cfg;
    cfg_for(&cfg, SL_FEATURES_CONV);
    cfg.ring_cap = 7;
    init_with(&cfg);
    assert_int_equal(step(g_l, g_r), LRV_OK);
    int n0[LRV_CLASSES];
    for (int c = 0; c < LRV_CLASSES; c++) n0[c] = g_out.n_added[c];
    assert_true(n0[LRV_CLASS_SUPER_GROUND] > 7 || n0[LRV_CLASS_GROUND] > 7);
    assert_int_equal(step(g_l, g_r), LRV_OK);
    for (int c = 0; c < LRV_CLASSES; c++) {
        const int total = 2 * n0[c];
        const int live = total < 7 ? total : 7;
        assert_int_equal(sl_ring_count(&g_s, c), live);
        /* the newest `live` of the 2 n0 pushes: frame 1's last ones, then frame 0's */
        for (int i = 0; i < live; i++) {
            const sl_sample_t *sm = sample(c, i);
            const int push = total - live + i;
            assert_int_equal(sample_frame(sm), push >= n0[c] ? 1 : 0);
            assert_int_equal(sm->label, c);
        }
    }
}

/* One epoch per frame learns the scene: the classifier's argmax agrees with
 * the supervisor on >= 90% of the labelled windows; confidence rises. */
#define NF 20
static void test_sl_learns(void **state)
{
    (void)state;
    render_box();
    make_conv();
    make_w0(0);
    sl_cfg_t cfg;
    cfg_for(&cfg, SL_FEATURES_CONV);
    /* the box scene's label mix this test was sized for (footline windows among
     * them): the centre-half footline rows; the default's lower half labels the
     * box's foot windows ground or obstacle instead, which tests the supervisor,
     * not the learning */
    cfg.sup.foot_rows = SUP_FOOT_ROWS_CENTRE;
    init_with(&cfg);
    int agree = 0, labelled = 0, agree_lethal = 0;
    int conf[LRV_CLASSES][LRV_CLASSES] = { { 0 } };
    int capped_at = -1;
    uint16_t conf0 = 0;
    cfg.sgd.lr_q0_31 = INT32_C(1) << 27;    /* 2^-4: the random features spread only ~0.1 */
    cfg.sgd.decay_q0_31 = INT32_C(1) << 15; /* 2^-16 */
    cfg.label_max_range_m = 0.0f;         /* every labelled window, so the super-obstacle buffer fills */
    init_with(&cfg);
    for (int f = 0; f < NF; f++) {
        assert_int_equal(step(g_l, g_r), LRV_OK);
        assert_true(g_out.trained);
        weights_bounded();
        if (f == 0) conf0 = g_out.conf_uq0_16;
        /* the same scene every frame: each buffer holds min(1000, (f + 1) x
         * its frame's samples) (none expire before frame 20), and the
         * super-obstacle buffer reaches the 1000 cap */
        for (int c = 0; c < LRV_CLASSES; c++) {
            const int want = (f + 1) * g_out.n_added[c];
            assert_int_equal(sl_ring_count(&g_s, c), want < SL_RING_CAP ? want : SL_RING_CAP);
            if (want >= SL_RING_CAP) capped_at = capped_at < 0 ? f : capped_at;
        }
        if (f == NF - 1) {
            for (int i = 0; i < g_out.n_points; i++) {
                const sl_point_t *o = &g_out.pts[i];
                if (o->label == LRV_CLASS_NONE || (o->pyr_flags & PYR_WIN_OFF_IMAGE)) continue;
                labelled++;
                agree += o->cls == o->label;
                agree_lethal += lrv_class_lethal(o->cls) == lrv_class_lethal(o->label);
                conf[o->label][o->cls]++;
            }
            for (int a = 0; a < LRV_CLASSES; a++)
                print_message("  label %d classified as 0..4: %d %d %d %d %d\n", a, conf[a][0], conf[a][1], conf[a][2],
                              conf[a][3], conf[a][4]);
        }
    }
    print_message("learning: after %d frames %d of %d labelled windows agree (%d lethality), confidence %u -> %u "
                  "(Q0.16)\n",
                  NF, agree, labelled, agree_lethal, conf0, g_out.conf_uq0_16);
    print_message("ring cap 1000 reached at frame %d\n", capped_at);
    assert_true(capped_at >= 0 && capped_at < NF);
    assert_true(labelled >= 100);
    assert_true(agree * 10 >= labelled * 9);
    assert_true(agree_lethal * 20 >= labelled * 19);
    /* the training share of the last epoch rose to 0.85 (of the 20 frames'
     * buffered samples, the box's obstacle/super-obstacle pair untrained
     * against each other) */
    assert_true(g_out.conf_uq0_16 > conf0);
    assert_true(g_out.conf_uq0_16 >= 55705);
}

/* fixed_w0: weights never change, buffers still fill, no training. */
static void test_sl_fixed_w0(void **state)
{
    (void)state;
    render_box();
    make_conv();
    make_w0(1);
    sl_cfg_t cfg;
    cfg_for(&cfg, SL_FEATURES_CONV);
    cfg.fixed_w0 = 1;
    init_with(&cfg);
    for (int f = 0; f < 3; f++) {
        assert_int_equal(step(g_l, g_r), LRV_OK);
        assert_true(g_out.supervised);
        assert_false(g_out.trained);
        assert_memory_equal(weights(), &g_w0, sizeof g_w0);
        int live = 0;
        for (int c = 0; c < 5; c++) live += g_out.n_live[c];
        assert_true(live > 0);
        assert_int_equal(g_out.conf_samples, live);
        /* likelihoods are W0's forward pass */
        for (int i = 0; i < g_out.n_points; i += 17) {
            uint16_t p[5];
            assert_int_equal(k_logreg_forward_s16(&g_s.ctx, &g_w0, 1, g_s.feat[i], p), LRV_OK);
            assert_memory_equal(p, g_out.pts[i].p_uq0_16, sizeof p);
        }
    }
}

/* RBF features: the module's u8 planes follow the documented mapping. */
static void test_sl_rbf_features(void **state)
{
    (void)state;
    render_box();
    make_rbf();
    make_w0(0);
    sl_cfg_t cfg;
    cfg_for(&cfg, SL_FEATURES_RBF);
    init_with(&cfg);
    assert_int_equal(step(g_l, g_r), LRV_OK);
    assert_true(g_out.supervised && g_out.trained);
    check_points();
    static uint8_t y[PYR_ROW_H * PYR_MAX_W], u[PYR_ROW_H * PYR_MAX_W], v[PYR_ROW_H * PYR_MAX_W];
    int checked = 0, distinct = 0;
    k_ctx_t kctx;
    assert_int_equal(k_ctx_init(&kctx, NULL, 0), LRV_OK);
    for (int k = 0; k < PYR_ROWS; k++) {
        const pyr_row_t *row = &g_s.pyr_out.rows[k];
        const int w = row->width;
        const int16_t *yuv = g_s.pyr_out.yuv[k];
        const int n = PYR_ROW_H * w;
        for (int i = 0; i < n; i++) {
            /* Y' * 128 rounded, clamped; U, V back to u8 exactly */
            const double yy = floor(yuv[i] / 1024.0 * 128.0 + 0.5);
            y[i] = (uint8_t)(yy < 0 ? 0 : yy > 255 ? 255 : yy);
            assert_int_equal(yuv[n + i] % 4, 0);
            u[i] = (uint8_t)(yuv[n + i] / 4 + 128);
            v[i] = (uint8_t)(yuv[2 * n + i] / 4 + 128);
        }
        for (int j = 0; j < row->n_windows; j += 5) {
            int16_t f[100];
            const k_rbf_planes_t img = { y, u, v, w };
            assert_int_equal(k_rbf_u8(&kctx, &g_rbf, (k_dims_t){ w, 12 }, &img, (k_rbf_window_t){ 4 * j + 7, 1 }, f),
                             LRV_OK);
            assert_memory_equal(f, g_s.feat[row->first_window + j], sizeof f);
            checked++;
            distinct += f[0] != g_s.feat[row->first_window][0];
        }
    }
    print_message("rbf: %d windows checked, %d differ from their row's first\n", checked, distinct);
    assert_true(checked > 30);
    assert_true(distinct > 0);
}

/* A hundred adversarial frames (saturated, noise, mismatched pairs, some
 * real ones between) with a huge learning rate: statuses OK, weights within
 * the bound, buffers within 1000 and their samples younger than 20 frames. */
static void test_sl_adversarial(void **state)
{
    (void)state;
    render_box();
    make_conv();
    make_w0(1);
    sl_cfg_t cfg;
    cfg_for(&cfg, SL_FEATURES_CONV);
    cfg.sgd.lr_q0_31 = INT32_MAX;
    cfg.sgd.decay_q0_31 = 0;
    init_with(&cfg);
    g_rng = 0xbad5eedu;
    int supervised = 0, trained = 0, no_pyr = 0;
    for (int f = 0; f < 100; f++) {
        const int kind = f % 6;
        const uint8_t *l = g_nl, *r = g_nr;
        switch (kind) {
        case 0: l = g_l; r = g_r; break;                    /* real frame */
        case 1: memset(g_nl, 255, sizeof g_nl); r = g_nl; break;   /* saturated */
        case 2: memset(g_nl, 0, sizeof g_nl); r = g_nl; break;     /* black */
        case 3:                                               /* independent noise */
            for (size_t i = 0; i < sizeof g_nl; i++) {
                g_nl[i] = (uint8_t)rnd();
                g_nr[i] = (uint8_t)rnd();
            }
            break;
        case 4:                                               /* real left, noise right */
            l = g_l;
            for (size_t i = 0; i < sizeof g_nr; i++) g_nr[i] = (uint8_t)(rnd() | 0x80);
            break;
        default:                                              /* salt and pepper over the scene */
            memcpy(g_nl, g_l, sizeof g_nl);
            memcpy(g_nr, g_r, sizeof g_nr);
            for (int i = 0; i < W * H / 8; i++) {
                const uint32_t p = rnd() % (W * H);
                g_nl[3 * p] = g_nl[3 * p + 1] = g_nl[3 * p + 2] = (rnd() & 1) ? 255 : 0;
                const uint32_t q = rnd() % (W * H);
                g_nr[3 * q] = g_nr[3 * q + 1] = g_nr[3 * q + 2] = (rnd() & 1) ? 255 : 0;
            }
            break;
        }
        assert_int_equal(step(l, r), LRV_OK);
        supervised += g_out.supervised;
        trained += g_out.trained;
        no_pyr += g_out.pyr_status != LRV_OK;
        if (!g_out.supervised) assert_false(g_out.trained);
        weights_bounded();
        if (g_out.pyr_status == LRV_OK) check_points();
        for (int c = 0; c < LRV_CLASSES; c++) {
            const int n = sl_ring_count(&g_s, c);
            assert_true(n >= 0 && n <= SL_RING_CAP);
            for (int i = 0; i < n; i++) {
                const sl_sample_t *sm = sample(c, i);
                assert_true(f - sample_frame(sm) >= 0 && f - sample_frame(sm) < 20);
                assert_int_equal(sm->label, c);
            }
        }
    }
    int32_t wmax = 0;
    for (int c = 0; c < K_LOGREG_CLASSES; c++)
        for (int j = 0; j < K_LOGREG_FEATURES; j++) {
            const int32_t a = weights()->w[c][j] < 0 ? -weights()->w[c][j] : weights()->w[c][j];
            if (a > wmax) wmax = a;
        }
    print_message("adversarial: 100 frames, %d supervised, %d trained, %d without a pyramid, max |w| %.3f\n",
                  supervised, trained, no_pyr, wmax / 8388608.0);
    assert_true(supervised >= 17 && trained >= 17);
    assert_true(supervised < 100);
}

/* Golden hash of the outputs after 3 frames (same on x86-64, aarch64, i686). */
static void test_sl_golden(void **state)
{
    (void)state;
    render_box();
    make_conv();
    make_w0(1);
    sl_cfg_t cfg;
    cfg_for(&cfg, SL_FEATURES_CONV);
    cfg.sgd.lr_q0_31 = INT32_C(1) << 25;    /* the hash was taken at 2^-6, 2^-16: pinned, not the default */
    cfg.sgd.decay_q0_31 = INT32_C(1) << 15;
    cfg.label_max_range_m = 0.0f;
    init_with(&cfg);
    uint32_t h = 2166136261u;
    for (int f = 0; f < 3; f++) {
        assert_int_equal(step(g_l, g_r), LRV_OK);
        for (int i = 0; i < g_out.n_points; i++) {
            const sl_point_t *o = &g_out.pts[i];
            h = lrv_test_fnv1a(h, o->xyz, sizeof o->xyz);
            h = lrv_test_fnv1a(h, o->p_uq0_16, sizeof o->p_uq0_16);
            /* classes hashed in the numbering the hash was taken in
             * (1..5, 0 none): the datasets' label encoding */
            const uint8_t cls_old = lrv_class_to_dataset_label(o->cls);
            const uint8_t label_old = lrv_class_to_dataset_label(o->label);
            h = lrv_test_fnv1a(h, &cls_old, 1);
            h = lrv_test_fnv1a(h, &label_old, 1);
        }
        h = lrv_test_fnv1a(h, &g_out.conf_uq0_16, sizeof g_out.conf_uq0_16);
        h = lrv_test_fnv1a(h, g_out.n_live, sizeof g_out.n_live);
    }
    h = lrv_test_fnv1a(h, weights(), sizeof(k_logreg_weights_t));
    print_message("golden: 3 frames, %d points, hash 0x%08x\n", g_out.n_points, h);
    assert_int_equal(h, 0x6d24d5f3u);   /* issue 15: the supervisor's foot_rows LOWER (was 0xcc0a4b3a) */
}

/* ---- the stereo points 4..12 m (sl_out_t.stereo, sup_stereo_points) ------ */

/* The test's own decimation of the supervisor's last frame (its flags,
 * points and plane distances), with floating-point cells: for each 20 cm
 * cell of the band, the highest obstacle point or else the first ground
 * point. */
#define REF_N 122
static int32_t g_ref_obst[REF_N * REF_N], g_ref_gnd[REF_N * REF_N];
static int g_ref_nobst[REF_N * REF_N];

static void reference_cells(const sup_stereo_params_t *p)
{
    static uint8_t f[W * H];
    assert_int_equal(sup_flags_copy(&g_s.sup, f, sizeof f), LRV_OK);
    for (int c = 0; c < REF_N * REF_N; c++) g_ref_obst[c] = g_ref_gnd[c] = -1, g_ref_nobst[c] = 0;
    const sup_state_t *su = &g_s.sup;
    for (int32_t i = 0; i < su->n_points; i++) {
        const double x = su->xyz[3 * i], y = su->xyz[3 * i + 1], h = su->dist_pt[i];
        const double r = sqrt(x * x + y * y);
        if (r < p->min_range_mm || r > p->max_range_mm) continue;
        const int ground = (f[su->pix_of[i]] & SUP_PIX_GROUND) != 0, obst = (f[su->pix_of[i]] & SUP_PIX_OBST) != 0;
        const int c = ((int)floor(y / p->cell_mm) + REF_N / 2) * REF_N + (int)floor(x / p->cell_mm) + REF_N / 2;
        if (ground) {
            if (g_ref_gnd[c] < 0) g_ref_gnd[c] = i;
        } else if (obst && h <= p->max_height_mm && (h > 0 || h < -p->neg_obstacle_mm)) {
            g_ref_nobst[c]++;
            if (g_ref_obst[c] < 0 || h > su->dist_pt[g_ref_obst[c]]) g_ref_obst[c] = i;
        }
    }
}

static void check_stereo_against_reference(const sup_stereo_params_t *p)
{
    reference_cells(p);
    const sup_state_t *su = &g_s.sup;
    int k = 0;
    for (int c = 0; c < REF_N * REF_N; c++) {
        const int obst = g_ref_nobst[c] >= p->min_obstacle_points;
        const int32_t i = obst ? g_ref_obst[c] : g_ref_gnd[c];
        if (i < 0) continue;
        assert_true(k < g_out.n_stereo);
        const nav_point_t *o = &g_out.stereo[k++];
        assert_int_equal(o->x_mm, su->xyz[3 * i]);
        assert_int_equal(o->y_mm, su->xyz[3 * i + 1]);
        assert_int_equal(o->h_mm, su->dist_pt[i]);
        assert_int_equal(o->kind, obst ? NAV_PT_OBSTACLE : NAV_PT_GROUND);
        assert_int_equal(o->reserved, 0);
    }
    assert_int_equal(k, g_out.n_stereo);
}

/* On the box scene: the stereo points are the supervisor's own, one per
 * 20 cm cell 4..12 m; the box face (x = 7 m, |y| <= 1 m) is obstacle cells
 * along its whole width at its known position, the ground before it is
 * ground; the windows' outputs do not depend on the stereo points. */
static void test_sl_stereo_points(void **state)
{
    (void)state;
    render_box();
    make_conv();
    make_w0(1);
    sl_cfg_t cfg;
    cfg_for(&cfg, SL_FEATURES_CONV);
    init_with(&cfg);
    lrv_heap_guard_arm();
    assert_int_equal(step(g_l, g_r), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
    assert_true(g_out.supervised);
    check_stereo_against_reference(&cfg.stereo_pts);
    int face_cells[10] = { 0 }, obst_off = 0, ground_before = 0, obst_before = 0;
    double dmax = 0.0;
    for (int k = 0; k < g_out.n_stereo; k++) {
        const nav_point_t *o = &g_out.stereo[k];
        const double x = o->x_mm / 1000.0, y = o->y_mm / 1000.0, r = sqrt(x * x + y * y);
        assert_true(r >= 4.0 && r <= 12.0);
        if (o->kind == NAV_PT_OBSTACLE) {
            assert_true(o->h_mm > 150 && o->h_mm <= 1500);
            if (fabs(x - LRV_TEST_BOX_X) <= 0.3 && fabs(y) <= LRV_TEST_BOX_HW) {
                const int j = (int)floor((y + 1.0) / 0.2);
                face_cells[j < 0 ? 0 : j > 9 ? 9 : j]++;
            } else {
                obst_off++;
            }
            const double dx = fabs(x - LRV_TEST_BOX_X), dy = fmax(0.0, fabs(y) - LRV_TEST_BOX_HW);
            if (sqrt(dx * dx + dy * dy) > dmax) dmax = sqrt(dx * dx + dy * dy);
        } else if (x < LRV_TEST_BOX_X - 0.5 && fabs(y) < 1.5) {
            ground_before++;
        }
        if (o->kind == NAV_PT_OBSTACLE && x < LRV_TEST_BOX_X - 0.6) obst_before++;
    }
    int face = 0;
    for (int j = 0; j < 10; j++) face += face_cells[j] > 0;
    print_message("stereo points: %d (bound %d); the face's 10 20-cm strips %d with obstacle cells, %d obstacle "
                  "cells elsewhere, all within %.2f m of it; before it %d ground, %d obstacle\n", g_out.n_stereo,
                  sup_stereo_max_points(&cfg.stereo_pts), face, obst_off, dmax, ground_before, obst_before);
    /* every 20 cm of the face's width has its obstacle cells within 0.3 m of x = 7 m; the few others are
     * the supervisor's edge points (its corners' mixed pixels), all within 0.6 m of the face */
    assert_int_equal(face, 10);
    assert_true(obst_off <= 15);
    assert_true(dmax < 0.6);
    assert_true(ground_before > 100);
    assert_int_equal(obst_before, 0);

    /* other parameters: 10 cm cells, 4..7 m, two obstacle points per cell; the same reference */
    static sl_out_t out_default;
    memcpy(&out_default, &g_out, sizeof g_out);
    sl_cfg_t cfg2 = cfg;
    cfg2.stereo_pts.cell_mm = 100;
    cfg2.stereo_pts.max_range_mm = 7000;
    cfg2.stereo_pts.min_obstacle_points = 2;
    cfg2.stereo_pts.neg_obstacle_mm = 0;
    init_with(&cfg2);
    assert_int_equal(step(g_l, g_r), LRV_OK);
    check_stereo_against_reference(&cfg2.stereo_pts);
    assert_true(g_out.n_stereo > 0 && g_out.n_stereo != out_default.n_stereo);
    /* everything before the stereo points is as with the defaults */
    assert_memory_equal(&g_out, &out_default, offsetof(sl_out_t, n_stereo));

    /* a frame the supervisor refuses: no stereo points */
    memset(g_nl, 128, sizeof g_nl);
    assert_int_equal(step(g_nl, g_nl), LRV_OK);
    assert_false(g_out.supervised);
    assert_int_equal(g_out.n_stereo, 0);
    /* a band whose bound exceeds SL_MAX_STEREO is refused at init */
    cfg2 = cfg;
    cfg2.stereo_pts.cell_mm = 100;
    cfg2.stereo_pts.min_range_mm = 0;
    cfg2.stereo_pts.max_range_mm = 7400;
    assert_true(sup_stereo_max_points(&cfg2.stereo_pts) > SL_MAX_STEREO);
    assert_string_equal(sl_cfg_check(&cfg2), "stereo_pts");
    assert_int_equal(sl_init(&g_s, &cfg2), LRV_ERR_RANGE);
    cfg2 = cfg;
    cfg2.stereo_pts.cell_mm = 50;
    assert_string_equal(sl_cfg_check(&cfg2), "stereo_pts");
    assert_true(sup_stereo_max_points(&cfg.stereo_pts) <= SL_MAX_STEREO);
}

/* Golden hash of the stereo points of the first two frames on the box scene
 * (the same on x86-64, aarch64 and i686). */
static void test_sl_stereo_golden(void **state)
{
    (void)state;
    render_box();
    make_conv();
    make_w0(1);
    sl_cfg_t cfg;
    cfg_for(&cfg, SL_FEATURES_CONV);
    init_with(&cfg);
    uint32_t h = 2166136261u;
    for (int f = 0; f < 2; f++) {
        assert_int_equal(step(g_l, g_r), LRV_OK);
        h = lrv_test_fnv1a(h, &g_out.n_stereo, sizeof g_out.n_stereo);
        h = lrv_test_fnv1a(h, g_out.stereo, (size_t)g_out.n_stereo * sizeof(nav_point_t));
    }
    print_message("stereo golden: %d points, hash 0x%08x\n", g_out.n_stereo, h);
    assert_int_equal(h, 0x2d96cf69u);
}

static void test_sl_bad_args(void **state)
{
    (void)state;
    render_box();
    make_conv();
    make_rbf();
    make_w0(0);
    print_message("sizeof sl_state_t %lu, sl_out_t %lu, sl_ring_t %lu bytes\n", (unsigned long)sizeof(sl_state_t),
                  (unsigned long)sizeof(sl_out_t), (unsigned long)sizeof(sl_ring_t));
    sl_cfg_t cfg;
    cfg_for(&cfg, SL_FEATURES_CONV);
    assert_int_equal(sl_init(NULL, &cfg), LRV_ERR_ARG);
    assert_int_equal(sl_init(&g_s, NULL), LRV_ERR_ARG);
    cfg.w0 = NULL;
    assert_int_equal(sl_init(&g_s, &cfg), LRV_ERR_ARG);
    assert_string_equal(sl_cfg_check(&cfg), "w0");
    cfg_for(&cfg, SL_FEATURES_CONV);
    cfg.conv = NULL;
    assert_int_equal(sl_init(&g_s, &cfg), LRV_ERR_ARG);
    cfg_for(&cfg, SL_FEATURES_CONV);
    cfg.ring_cap = SL_RING_CAP + 1;
    assert_int_equal(sl_init(&g_s, &cfg), LRV_ERR_RANGE);
    assert_string_equal(sl_cfg_check(&cfg), "ring_cap");
    cfg_for(&cfg, SL_FEATURES_CONV);
    cfg.expire_ns = 0;
    assert_int_equal(sl_init(&g_s, &cfg), LRV_ERR_RANGE);
    assert_string_equal(sl_cfg_check(&cfg), "expire_ns");
    cfg_for(&cfg, SL_FEATURES_CONV);
    cfg.plane_hold_ns = -1;
    assert_int_equal(sl_init(&g_s, &cfg), LRV_ERR_RANGE);
    cfg_for(&cfg, SL_FEATURES_CONV);
    cfg.features = 7;
    assert_int_equal(sl_init(&g_s, &cfg), LRV_ERR_RANGE);
    cfg_for(&cfg, SL_FEATURES_CONV);
    cfg.sgd.lr_q0_31 = -1;
    assert_int_equal(sl_init(&g_s, &cfg), LRV_ERR_RANGE);
    static k_rbf_model_t unbuilt;
    cfg_for(&cfg, SL_FEATURES_RBF);
    cfg.rbf = &unbuilt;
    assert_int_equal(sl_init(&g_s, &cfg), LRV_ERR_STATE);
    cfg_for(&cfg, SL_FEATURES_CONV);
    cfg.sup.cam.width = 0;   /* the supervisor refuses its rig */
    assert_true(sl_init(&g_s, &cfg) < 0);
    /* a failed init leaves the state unusable */
    assert_int_equal(step(g_l, g_r), LRV_ERR_STATE);
    assert_int_equal(sl_features(&g_s), LRV_ERR_STATE);

    cfg_for(&cfg, SL_FEATURES_CONV);
    init_with(&cfg);
    sl_in_t in = { { INT64_C(1000000000), 0, 0 }, { 0, { 0, 0, 0 }, { 0, 0, 0 }, 0 }, W, H, g_l, g_r, NULL, NULL };
    assert_int_equal(sl_step(NULL, &in, &g_out), LRV_ERR_ARG);
    assert_int_equal(sl_step(&g_s, NULL, &g_out), LRV_ERR_ARG);
    assert_int_equal(sl_step(&g_s, &in, NULL), LRV_ERR_ARG);
    in.left_rgb = NULL;
    assert_int_equal(sl_step(&g_s, &in, &g_out), LRV_ERR_ARG);
    in.left_rgb = g_l;
    in.right_rgb = NULL;
    assert_int_equal(sl_step(&g_s, &in, &g_out), LRV_ERR_ARG);
    in.right_rgb = g_r;
    in.width = W - 1;
    assert_int_equal(sl_step(&g_s, &in, &g_out), LRV_ERR_SIZE);
    in.width = W;
    in.height = H + 1;
    assert_int_equal(sl_step(&g_s, &in, &g_out), LRV_ERR_SIZE);
    /* no pyramid yet: the stages refuse */
    assert_int_equal(sl_features(&g_s), LRV_ERR_STATE);
    assert_int_equal(sl_classify(&g_s, &g_out), LRV_ERR_STATE);
    assert_int_equal(sl_features(NULL), LRV_ERR_ARG);
    assert_int_equal(sl_train(NULL, NULL), LRV_ERR_ARG);
    assert_int_equal(sl_classify(&g_s, NULL), LRV_ERR_ARG);
    /* none of the refused calls counted a frame */
    assert_int_equal(step(g_l, g_r), LRV_OK);
    assert_int_equal(g_out.frame, 0);
    /* time must run forward: the same or an earlier capture time is refused
     * and changes nothing */
    in.height = H;
    in.stamp.t_ns = g_s.last_t_ns;
    assert_int_equal(sl_step(&g_s, &in, &g_out), LRV_ERR_RANGE);
    in.stamp.t_ns = g_s.last_t_ns - 1;
    assert_int_equal(sl_step(&g_s, &in, &g_out), LRV_ERR_RANGE);
    assert_int_equal(g_s.frame, 1);
    {
        k_logreg_weights_t w;
        sl_telemetry_t t;
        assert_int_equal(sl_weights_copy(NULL, &w), LRV_ERR_ARG);
        assert_int_equal(sl_weights_copy(&g_s, NULL), LRV_ERR_ARG);
        assert_int_equal(sl_telemetry(&g_s, NULL), LRV_ERR_ARG);
        assert_int_equal(sl_telemetry(&g_s, &t), LRV_OK);
        assert_int_equal(t.sl.steps, 1);          /* the refused calls are not steps */
        assert_int_equal(t.sl.assert_failures, 0);
    }
    /* an unsupervised frame with no plane held and a default plane the
     * pyramid refuses (a wall): empty output, nothing trained, status OK */
    cfg_for(&cfg, SL_FEATURES_CONV);
    cfg.default_plane.n[0] = 1.0f;
    cfg.default_plane.n[2] = 0.0f;
    init_with(&cfg);
    memset(g_nl, 128, sizeof g_nl);
    assert_int_equal(step(g_nl, g_nl), LRV_OK);
    assert_false(g_out.supervised);
    assert_int_equal(g_out.plane_source, SL_PLANE_DEFAULT);
    assert_int_equal(g_out.pyr_status, LRV_ERR_RANGE);
    assert_int_equal(g_out.n_points, 0);
    assert_false(g_out.trained);
    assert_int_equal(sl_classify(&g_s, &g_out), LRV_ERR_STATE);
    assert_int_equal(g_out.frame, 0);
    assert_int_equal(step(g_nl, g_nl), LRV_OK);
    assert_int_equal(g_out.frame, 1);
    /* frame numbers used up */
    g_s.frame = INT32_MAX - 1;
    assert_int_equal(step(g_nl, g_nl), LRV_ERR_RANGE);
    assert_int_equal(g_s.frame, INT32_MAX - 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sl_bad_args),
        cmocka_unit_test(test_sl_samples_enter_buffers),
        cmocka_unit_test(test_sl_expiry_exact),
        cmocka_unit_test(test_sl_ring_cap),
        cmocka_unit_test(test_sl_learns),
        cmocka_unit_test(test_sl_fixed_w0),
        cmocka_unit_test(test_sl_rbf_features),
        cmocka_unit_test(test_sl_adversarial),
        cmocka_unit_test(test_sl_golden),
        cmocka_unit_test(test_sl_stereo_points),
        cmocka_unit_test(test_sl_stereo_golden),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
