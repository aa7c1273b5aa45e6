/* sim_noise.c - deterministic PRNG and lattice noise; see sim_noise.h. */
#include "sim/sim_noise.h"

#include <math.h>

uint64_t sim_splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

uint64_t sim_hash64(uint64_t a, uint64_t b)
{
    uint64_t s = a ^ ((b << 29) | (b >> 35)) ^ (b * 0xd6e8feb86659fd93ull);
    return sim_splitmix64(&s);
}

uint32_t sim_hash2i(int32_t x, int32_t y, uint32_t salt)
{
    uint32_t h = (uint32_t)x * 0x8da6b343u ^ (uint32_t)y * 0xd8163841u ^ salt * 0xcb1ab31fu;
    h ^= h >> 16; h *= 0x85ebca6bu;
    h ^= h >> 13; h *= 0xc2b2ae35u;
    h ^= h >> 16;
    return h;
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

void sim_rng_seed(sim_rng_t *r, uint64_t seed, uint64_t tag)
{
    uint64_t st = sim_hash64(seed, tag);
    int i;
    for (i = 0; i < 4; i++)
        r->s[i] = sim_splitmix64(&st);
}

uint64_t sim_rng_u64(sim_rng_t *r)
{
    uint64_t *s = r->s;
    uint64_t out = rotl(s[1] * 5u, 7) * 9u;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0]; s[3] ^= s[1]; s[1] ^= s[2]; s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return out;
}

double sim_rng_unit(sim_rng_t *r) { return (double)(sim_rng_u64(r) >> 11) * (1.0 / 9007199254740992.0); }

double sim_rng_range(sim_rng_t *r, double lo, double hi) { return lo + (hi - lo) * sim_rng_unit(r); }

uint32_t sim_rng_below(sim_rng_t *r, uint32_t n)
{
    return (uint32_t)(((sim_rng_u64(r) >> 32) * (uint64_t)n) >> 32);
}

double sim_rng_normal(sim_rng_t *r)
{
    double u1 = 1.0 - sim_rng_unit(r);   /* (0, 1] */
    double u2 = sim_rng_unit(r);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

/* ---- lattice noise ------------------------------------------------------ */

static double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
static double lerp(double a, double b, double t) { return a + (b - a) * t; }

static double lattice_value(int32_t x, int32_t y, uint32_t salt)
{
    return (double)sim_hash2i(x, y, salt) * (2.0 / 4294967295.0) - 1.0;
}

/* 16 unit gradients, evenly spaced in angle. */
static const double k_grad[16][2] = {
    { 1.0000000, 0.0000000 }, { 0.9238795, 0.3826834 }, { 0.7071068, 0.7071068 }, { 0.3826834, 0.9238795 },
    { 0.0000000, 1.0000000 }, { -0.3826834, 0.9238795 }, { -0.7071068, 0.7071068 }, { -0.9238795, 0.3826834 },
    { -1.0000000, 0.0000000 }, { -0.9238795, -0.3826834 }, { -0.7071068, -0.7071068 }, { -0.3826834, -0.9238795 },
    { 0.0000000, -1.0000000 }, { 0.3826834, -0.9238795 }, { 0.7071068, -0.7071068 }, { 0.9238795, -0.3826834 },
};

static double grad_dot(int32_t ix, int32_t iy, uint32_t salt, double dx, double dy)
{
    const double *g = k_grad[sim_hash2i(ix, iy, salt) >> 28];
    return g[0] * dx + g[1] * dy;
}

double sim_noise_value2(double x, double y, uint32_t salt)
{
    double fx = floor(x), fy = floor(y);
    int32_t ix = (int32_t)fx, iy = (int32_t)fy;
    double tx = fade(x - fx), ty = fade(y - fy);
    double a = lerp(lattice_value(ix, iy, salt), lattice_value(ix + 1, iy, salt), tx);
    double b = lerp(lattice_value(ix, iy + 1, salt), lattice_value(ix + 1, iy + 1, salt), tx);
    return lerp(a, b, ty);
}

/* Gradient noise at (x, y) with lattice indices wrapped by px, py (0: none). */
static double grad_noise_xy(double x, double y, int px, int py, uint32_t salt)
{
    double fx = floor(x), fy = floor(y);
    int32_t ix = (int32_t)fx, iy = (int32_t)fy;
    double dx = x - fx, dy = y - fy;
    int32_t x0 = ix, x1 = ix + 1, y0 = iy, y1 = iy + 1;
    double tx = fade(dx), ty = fade(dy), a, b;
    if (px > 0) { x0 = ((x0 % px) + px) % px; x1 = ((x1 % px) + px) % px; }
    if (py > 0) { y0 = ((y0 % py) + py) % py; y1 = ((y1 % py) + py) % py; }
    a = lerp(grad_dot(x0, y0, salt, dx, dy), grad_dot(x1, y0, salt, dx - 1.0, dy), tx);
    b = lerp(grad_dot(x0, y1, salt, dx, dy - 1.0), grad_dot(x1, y1, salt, dx - 1.0, dy - 1.0), tx);
    return 1.41421356 * lerp(a, b, ty);
}

static double grad_noise(double x, double y, int period, uint32_t salt)
{
    return grad_noise_xy(x, y, period, period, salt);
}

double sim_noise_grad2(double x, double y, uint32_t salt) { return grad_noise(x, y, 0, salt); }

double sim_noise_grad2p(double x, double y, int period, uint32_t salt)
{
    return grad_noise(x, y, period < 1 ? 1 : period, salt);
}

double sim_noise_fbm2(double x, double y, int octaves, double lacunarity, double gain, uint32_t salt)
{
    double sum = 0.0, norm = 0.0, amp = 1.0, f = 1.0;
    int k;
    for (k = 0; k < octaves; k++) {
        /* Each octave is offset so lattice points do not line up at the origin. */
        sum += amp * grad_noise(x * f + 17.13 * k, y * f - 31.7 * k, 0, salt + 977u * (uint32_t)k);
        norm += amp;
        amp *= gain;
        f *= lacunarity;
    }
    return norm > 0.0 ? sum / norm : 0.0;
}

double sim_noise_ridged2(double x, double y, int octaves, double gain, uint32_t salt)
{
    double sum = 0.0, norm = 0.0, amp = 1.0, f = 1.0;
    int k;
    for (k = 0; k < octaves; k++) {
        double n = 1.0 - fabs(grad_noise(x * f + 5.3 * k, y * f + 11.9 * k, 0, salt + 131u * (uint32_t)k));
        sum += amp * n * n;
        norm += amp;
        amp *= gain;
        f *= 2.0;
    }
    return norm > 0.0 ? sum / norm : 0.0;
}

double sim_noise_fbm2p(double x, double y, int period, int octaves, double gain, uint32_t salt)
{
    double sum = 0.0, norm = 0.0, amp = 1.0, f = 1.0;
    int k, p = period < 1 ? 1 : period;
    for (k = 0; k < octaves; k++) {
        /* Integer offsets keep the octave periodic. */
        sum += amp * grad_noise(x * f + 17.0 * k, y * f + 29.0 * k, p, salt + 977u * (uint32_t)k);
        norm += amp;
        amp *= gain;
        f *= 2.0;
        p *= 2;
    }
    return norm > 0.0 ? sum / norm : 0.0;
}

void sim_noise_worley2p(double x, double y, int period, double jitter, uint32_t salt, sim_worley_t *out)
{
    double fx = floor(x), fy = floor(y);
    int32_t ix = (int32_t)fx, iy = (int32_t)fy;
    int p = period < 1 ? 1 : period;
    double best = 1e30, second = 1e30;
    int i, j;
    out->id = 0; out->dx = 0.0; out->dy = 0.0;
    for (j = -1; j <= 1; j++) {
        for (i = -1; i <= 1; i++) {
            int32_t cx = ix + i, cy = iy + j;
            int32_t wx = ((cx % p) + p) % p, wy = ((cy % p) + p) % p;
            uint32_t h = sim_hash2i(wx, wy, salt);
            double px = (double)cx + 0.5 + jitter * (((double)(h & 0xffffu) / 65535.0) - 0.5);
            double py = (double)cy + 0.5 + jitter * (((double)(h >> 16) / 65535.0) - 0.5);
            double ddx = x - px, ddy = y - py, d = sqrt(ddx * ddx + ddy * ddy);
            if (d < best) {
                second = best; best = d;
                out->id = sim_hash2i(wx, wy, salt ^ 0x5bd1e995u);
                out->dx = ddx; out->dy = ddy;
            } else if (d < second) {
                second = d;
            }
        }
    }
    out->f1 = best;
    out->f2 = second;
}

double sim_noise_fbm2pxy(double x, double y, int px, int py, int octaves, double gain, uint32_t salt)
{
    double sum = 0.0, norm = 0.0, amp = 1.0, f = 1.0;
    int k, qx = px < 1 ? 1 : px, qy = py < 1 ? 1 : py;
    for (k = 0; k < octaves; k++) {
        sum += amp * grad_noise_xy(x * f + 17.0 * k, y * f + 29.0 * k, qx, qy, salt + 977u * (uint32_t)k);
        norm += amp;
        amp *= gain;
        f *= 2.0;
        qx *= 2;
        qy *= 2;
    }
    return norm > 0.0 ? sum / norm : 0.0;
}
