/* sim_light.c - lighting presets; see sim_light.h. */
#include "sim/sim_light.h"

#include <math.h>
#include <string.h>

#define PI_D 3.14159265358979323846

static const char *const k_names[SIM_LIGHT_COUNT] = { "noon", "dusk", "overcast" };
static const char *const k_desc[SIM_LIGHT_COUNT] = {
    "the biome's own lighting (the default)",
    "low sun 9 deg up, warm orange, dimmer ambient, long shadows, orange horizon, more haze",
    "no direct sun or shadows, high flat ambient, grey sky, more haze",
};

uint32_t sim_light_count(void)
{
    return SIM_LIGHT_COUNT;
}

const char *sim_light_name(sim_light_preset_t p)
{
    return (unsigned)p < SIM_LIGHT_COUNT ? k_names[p] : NULL;
}

const char *sim_light_description(sim_light_preset_t p)
{
    return (unsigned)p < SIM_LIGHT_COUNT ? k_desc[p] : NULL;
}

lrv_status_t sim_light_from_name(const char *name, sim_light_preset_t *out)
{
    int k;
    if (!name || !out)
        return LRV_ERR_ARG;
    for (k = 0; k < SIM_LIGHT_COUNT; k++)
        if (!strcmp(name, k_names[k])) {
            *out = (sim_light_preset_t)k;
            return LRV_OK;
        }
    return LRV_ERR_NOT_FOUND;
}

static double lum3(const double c[3])
{
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

static double lumf(const float c[3])
{
    const double d[3] = { c[0], c[1], c[2] };
    return lum3(d);
}

double sim_light_ground_irradiance(const sim_lighting_t *l)
{
    double n, sz;
    if (!l)
        return 0.0;
    n = sqrt((double)l->sun_dir[0] * l->sun_dir[0] + (double)l->sun_dir[1] * l->sun_dir[1] +
             (double)l->sun_dir[2] * l->sun_dir[2]);
    sz = n > 0.0 ? l->sun_dir[2] / n : 0.0;
    return lumf(l->ambient_rgb) + lumf(l->sun_rgb) * (sz > 0.0 ? sz : 0.0);
}

static double srgb_to_lin(double c)
{
    c = c < 0.0 ? 0.0 : c > 1.0 ? 1.0 : c;
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

static double lin_to_srgb(double c)
{
    c = c < 0.0 ? 0.0 : c > 1.0 ? 1.0 : c;
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

/* sky[k] = the colour seen after exposure gain g: mix(base, target, m) in
 * sRGB, stored divided by g in linear light. */
static void sky_colour(float sky[3], const float base[3], const double target[3], double m, double g)
{
    int k;
    for (k = 0; k < 3; k++) {
        double seen = (1.0 - m) * base[k] + m * target[k];
        sky[k] = (float)lin_to_srgb(srgb_to_lin(seen) / g);
    }
}

lrv_status_t sim_light_apply(sim_light_preset_t p, const sim_lighting_t *base, sim_lighting_t *out,
                             float *exposure_gain)
{
    sim_lighting_t l;
    double e_base, e_new, g, target, az, hn;
    int k;
    if (!base || !out)
        return LRV_ERR_ARG;
    if ((unsigned)p >= SIM_LIGHT_COUNT)
        return LRV_ERR_RANGE;
    e_base = sim_light_ground_irradiance(base);
    hn = sqrt((double)base->sun_dir[0] * base->sun_dir[0] + (double)base->sun_dir[1] * base->sun_dir[1]);
    if (p == SIM_LIGHT_NOON) {
        *out = *base;
        if (exposure_gain)
            *exposure_gain = 1.0f;
        return LRV_OK;
    }
    if (!(e_base > 0.0) || !isfinite(e_base))
        return LRV_ERR_RANGE;
    l = *base;
    if (p == SIM_LIGHT_DUSK) {
        static const double tint[3] = SIM_LIGHT_DUSK_SUN_TINT, atint[3] = SIM_LIGHT_DUSK_AMBIENT_TINT;
        static const double zen[3] = SIM_LIGHT_DUSK_ZENITH, hor[3] = SIM_LIGHT_DUSK_HORIZON;
        const double el = SIM_LIGHT_DUSK_EL_DEG * PI_D / 180.0;
        double ls = lumf(base->sun_rgb) * SIM_LIGHT_DUSK_SUN_SCALE / lum3(tint);
        /* the world's own sun azimuth; a sun straight overhead has none: east */
        az = hn > 1e-9 ? atan2((double)base->sun_dir[1], (double)base->sun_dir[0]) : 0.0;
        l.sun_dir[0] = (float)(cos(el) * cos(az));
        l.sun_dir[1] = (float)(cos(el) * sin(az));
        l.sun_dir[2] = (float)sin(el);
        for (k = 0; k < 3; k++) {
            l.sun_rgb[k] = (float)(ls * tint[k]);
            l.ambient_rgb[k] = (float)(base->ambient_rgb[k] * SIM_LIGHT_DUSK_AMBIENT_SCALE * atint[k]);
        }
        e_new = sim_light_ground_irradiance(&l);
        target = SIM_LIGHT_DUSK_AE_TARGET;
        g = target * e_base / e_new;
        g = g < SIM_LIGHT_GAIN_MIN ? SIM_LIGHT_GAIN_MIN : g > SIM_LIGHT_GAIN_MAX ? SIM_LIGHT_GAIN_MAX : g;
        sky_colour(l.sky_zenith_rgb, base->sky_zenith_rgb, zen, SIM_LIGHT_DUSK_SKY_MIX, g);
        sky_colour(l.sky_horizon_rgb, base->sky_horizon_rgb, hor, SIM_LIGHT_DUSK_SKY_MIX, g);
        l.haze_m = (float)(base->haze_m * SIM_LIGHT_DUSK_HAZE_SCALE);
    } else {
        static const double atint[3] = SIM_LIGHT_OVERCAST_AMBIENT_TINT;
        static const double zen[3] = SIM_LIGHT_OVERCAST_ZENITH, hor[3] = SIM_LIGHT_OVERCAST_HORIZON;
        double la = e_base * SIM_LIGHT_OVERCAST_AMBIENT_SHARE / lum3(atint);
        l.sun_dir[0] = 0.0f;
        l.sun_dir[1] = 0.0f;
        l.sun_dir[2] = 1.0f;
        for (k = 0; k < 3; k++) {
            l.sun_rgb[k] = 0.0f;
            l.ambient_rgb[k] = (float)(la * atint[k]);
        }
        e_new = sim_light_ground_irradiance(&l);
        target = SIM_LIGHT_OVERCAST_AE_TARGET;
        g = target * e_base / e_new;
        g = g < SIM_LIGHT_GAIN_MIN ? SIM_LIGHT_GAIN_MIN : g > SIM_LIGHT_GAIN_MAX ? SIM_LIGHT_GAIN_MAX : g;
        sky_colour(l.sky_zenith_rgb, base->sky_zenith_rgb, zen, SIM_LIGHT_OVERCAST_SKY_MIX, g);
        sky_colour(l.sky_horizon_rgb, base->sky_horizon_rgb, hor, SIM_LIGHT_OVERCAST_SKY_MIX, g);
        l.haze_m = (float)(base->haze_m * SIM_LIGHT_OVERCAST_HAZE_SCALE);
    }
    *out = l;
    if (exposure_gain)
        *exposure_gain = (float)g;
    return LRV_OK;
}
