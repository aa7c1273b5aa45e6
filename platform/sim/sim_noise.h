/* sim_noise.h - deterministic random numbers and procedural noise for the
 * simulator's world generator (host only).
 *
 * Everything here is a pure function of its arguments and seeds: no rand(),
 * no clocks, no globals, so a world made from (biome, seed) is the same on
 * every run.  Floating point is IEEE double; results are identical between
 * runs of one build (the simulator is host-only, no cross-target promise).
 *
 * Random streams: sim_rng_t is xoshiro256** seeded through splitmix64.  A
 * generator stage derives its own stream with sim_rng_seed(r, seed, tag) so
 * that adding draws to one stage never shifts another stage's numbers.
 *
 * Noise: lattice noise addressed by integer hashing (no permutation table),
 * salted so that independent fields do not correlate.
 *   value and gradient (Perlin) noise, range about [-1, 1];
 *   fBm sums of octaves, normalised by the sum of amplitudes;
 *   periodic twins (suffix p) that repeat every period lattice cells, for
 *   seamless textures (the period doubles with every octave);
 *   Worley (cellular) noise: distances to the nearest and second nearest
 *   feature point and the nearest point's id, for pebbles, cells and cracks.
 */
#ifndef SIM_NOISE_H
#define SIM_NOISE_H

#include <stdint.h>

typedef struct {
    uint64_t s[4];
} sim_rng_t;

/* One splitmix64 step: advances *state and returns a well-mixed word. */
uint64_t sim_splitmix64(uint64_t *state);
/* A 64-bit mix of two words (splitmix finaliser of a ^ rot(b)). */
uint64_t sim_hash64(uint64_t a, uint64_t b);
/* 32-bit hash of a lattice point and a salt. */
uint32_t sim_hash2i(int32_t x, int32_t y, uint32_t salt);

/* Seeds r from (seed, tag): distinct tags give independent streams. */
void sim_rng_seed(sim_rng_t *r, uint64_t seed, uint64_t tag);
uint64_t sim_rng_u64(sim_rng_t *r);
/* Uniform in [0, 1), 53 bits. */
double sim_rng_unit(sim_rng_t *r);
/* Uniform in [lo, hi). */
double sim_rng_range(sim_rng_t *r, double lo, double hi);
/* Uniform integer in [0, n), n > 0 (multiply-shift, bias < 2^-32). */
uint32_t sim_rng_below(sim_rng_t *r, uint32_t n);
/* Standard normal (Box-Muller, one value per call). */
double sim_rng_normal(sim_rng_t *r);

/* Value noise, lattice spacing 1, quintic interpolation, [-1, 1]. */
double sim_noise_value2(double x, double y, uint32_t salt);
/* Gradient noise, lattice spacing 1, about [-1, 1]. */
double sim_noise_grad2(double x, double y, uint32_t salt);
/* fBm of gradient noise: octaves at frequency lacunarity^k, amplitude gain^k. */
double sim_noise_fbm2(double x, double y, int octaves, double lacunarity, double gain, uint32_t salt);
/* Ridged fBm (1 - |noise|, squared), [0, 1]; sharp crests. */
double sim_noise_ridged2(double x, double y, int octaves, double gain, uint32_t salt);

/* Periodic gradient noise: repeats every period (>= 1) lattice cells in x and y. */
double sim_noise_grad2p(double x, double y, int period, uint32_t salt);
/* Periodic fBm, lacunarity 2 (period doubles per octave). */
double sim_noise_fbm2p(double x, double y, int period, int octaves, double gain, uint32_t salt);

/* Periodic fBm with separate periods px, py (lattice cells) in x and y. */
double sim_noise_fbm2pxy(double x, double y, int px, int py, int octaves, double gain, uint32_t salt);

typedef struct {
    double f1, f2;      /* distance to the nearest and second nearest feature point */
    uint32_t id;        /* hash of the nearest point's cell (stable per cell) */
    double dx, dy;      /* vector from the nearest point to (x, y) */
} sim_worley_t;

/* Periodic Worley noise, one jittered point per unit cell; jitter in [0, 1]. */
void sim_noise_worley2p(double x, double y, int period, double jitter, uint32_t salt, sim_worley_t *out);

#endif
