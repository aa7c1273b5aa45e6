/* sim_biome.c - the biome tables; see sim_biome.h.
 *
 * Colours are sRGB tones read off photographs of each kind of ground (main
 * tone and a second tone the texture mixes in); the texture generator adds
 * the fine structure and the per-world variation around them.
 */
#include "sim/sim_biome.h"

#include <string.h>

#define C(r, g, b) { (float)(r) / 255.0f, (float)(g) / 255.0f, (float)(b) / 255.0f }

/* Obstacle surfaces common to every biome unless a biome overrides them. */
#define COMMON_SURFACES \
    [SIM_MAT_PAVEMENT]   = { C(86, 86, 89), C(104, 102, 100) }, \
    [SIM_MAT_LOG_WOOD]   = { C(104, 86, 68), C(74, 62, 50) }, \
    [SIM_MAT_BRICK]      = { C(148, 78, 58), C(122, 66, 52) }, \
    [SIM_MAT_CAR_PAINT]  = { C(150, 40, 36), C(40, 40, 42) }, \
    [SIM_MAT_FENCE_WOOD] = { C(142, 126, 104), C(108, 96, 80) }, \
    [SIM_MAT_GLASS]      = { C(58, 68, 80), C(120, 135, 150) }

/* The meadow's palette (also the lab world's). */
#define MEADOW_SURFACES \
    COMMON_SURFACES, \
    [SIM_MAT_GRASS]       = { C(84, 116, 46), C(128, 142, 62) }, \
    [SIM_MAT_DIRT]        = { C(118, 94, 70), C(96, 78, 58) }, \
    [SIM_MAT_GRAVEL]      = { C(132, 126, 118), C(104, 98, 90) }, \
    [SIM_MAT_LEAF_LITTER] = { C(128, 98, 60), C(96, 70, 44) }, \
    [SIM_MAT_MUD]         = { C(72, 58, 44), C(56, 46, 36) }, \
    [SIM_MAT_BARK]        = { C(92, 80, 68), C(62, 54, 46) }, \
    [SIM_MAT_FOLIAGE]     = { C(62, 96, 40), C(92, 124, 52) }, \
    [SIM_MAT_SCRUB]       = { C(118, 104, 84), C(150, 134, 108) }, \
    [SIM_MAT_TALL_GRASS]  = { C(128, 142, 70), C(166, 160, 96) }, \
    [SIM_MAT_ROCK]        = { C(140, 138, 130), C(112, 110, 104) },

static const sim_biome_params_t k_biomes[SIM_BIOME_COUNT] = {
    [SIM_BIOME_MEADOW] = {
        .name = "meadow",
        .description = "rolling green grassland with dirt patches, muddy hollows and a dirt trail, "
                       "sparse deciduous trees, bushes, rocks, pasture fences and a few logs",
        .base_slope = 0.03f, .hinges = 4, .hinge_slope = 0.04f,
        .relief_m = 1.8f, .relief_wl_m = 90.0f, .ridged = 0.0f,
        .undul_m = 0.35f, .undul_wl_m = 14.0f, .bump_m = 0.06f, .bump_wl_m = 3.0f,
        .base_material = SIM_MAT_GRASS,
        .n_patches = 4,
        .patches = {
            { SIM_MAT_DIRT, 0.07f, 10.0f, 0.0f, 0.3f, 0.0f },
            { SIM_MAT_MUD, 0.025f, 7.0f, 1.5f, 0.0f, 0.0f },
            { SIM_MAT_GRAVEL, 0.015f, 5.0f, -0.5f, 0.0f, 0.0f },
            { SIM_MAT_LEAF_LITTER, 0.03f, 6.0f, 0.0f, 0.0f, 2.5f },
        },
        .trail_material = SIM_MAT_DIRT, .trail_alt_material = SIM_MAT_GRASS, .trail_half_width = 1.3f,
        .road_material = SIM_MAT_DIRT, .road_half_width = 2.6f,
        .extra_paths = 2, .extra_path_material = SIM_MAT_DIRT, .extra_path_half_width = 1.2f,
        .edge_lining = 0.1f,
        .n_scatter = 5,
        .scatter = {
            { SIM_OBJ_TREE, 5.0f, 8.0f, 16.0f, 60.0f, 1.5f },
            { SIM_OBJ_BUSH, 10.0f, 0.6f, 1.4f, 40.0f, 1.0f },
            { SIM_OBJ_ROCK, 8.0f, 0.25f, 0.8f, 30.0f, 1.5f },
            { SIM_OBJ_SCRUB, 3.0f, 0.6f, 1.2f, 40.0f, 1.0f },
            { SIM_OBJ_LOG, 0.8f, 2.0f, 5.0f, 0.0f, 0.0f },
        },
        .conifer_share = 0.15f, .fences = 3, .buildings = 0, .vehicles = 0, .grass_patches = 3,
        .rgb = {
            MEADOW_SURFACES
        },
        .haze_min_m = 600.0f, .haze_max_m = 1400.0f, .overcast_max = 0.4f,
    },
    [SIM_BIOME_FOREST] = {
        .name = "forest",
        .description = "a narrow dirt trail through a dense mixed wood of conifers and broadleaf "
                       "trees on leaf litter, bordered by dry scrub, with fallen logs, bushes and mud",
        .base_slope = 0.05f, .hinges = 5, .hinge_slope = 0.08f,
        .relief_m = 2.5f, .relief_wl_m = 80.0f, .ridged = 0.0f,
        .undul_m = 0.4f, .undul_wl_m = 12.0f, .bump_m = 0.08f, .bump_wl_m = 3.0f,
        .base_material = SIM_MAT_LEAF_LITTER,
        .n_patches = 5,
        .patches = {
            { SIM_MAT_DIRT, 0.14f, 12.0f, 0.0f, 0.3f, 0.0f },
            { SIM_MAT_GRASS, 0.12f, 15.0f, -0.3f, 0.0f, -2.0f },
            { SIM_MAT_MUD, 0.05f, 6.0f, 1.5f, 0.0f, 0.0f },
            { SIM_MAT_GRAVEL, 0.01f, 4.0f, -1.0f, 0.5f, 0.0f },
            { SIM_MAT_LEAF_LITTER, 0.10f, 5.0f, 0.0f, 0.0f, 2.0f },
        },
        .trail_material = SIM_MAT_DIRT, .trail_alt_material = SIM_MAT_LEAF_LITTER, .trail_half_width = 1.0f,
        .road_material = SIM_MAT_DIRT, .road_half_width = 2.6f,
        .extra_paths = 1, .extra_path_material = SIM_MAT_DIRT, .extra_path_half_width = 1.0f,
        .edge_lining = 0.7f,
        .n_scatter = 5,
        .scatter = {
            { SIM_OBJ_TREE, 30.0f, 10.0f, 22.0f, 50.0f, 0.7f },
            { SIM_OBJ_SCRUB, 36.0f, 0.6f, 1.3f, 25.0f, 1.0f },
            { SIM_OBJ_BUSH, 10.0f, 0.7f, 1.5f, 30.0f, 1.0f },
            { SIM_OBJ_LOG, 5.0f, 2.0f, 7.0f, 0.0f, 0.0f },
            { SIM_OBJ_ROCK, 5.0f, 0.3f, 0.9f, 40.0f, 1.0f },
        },
        .conifer_share = 0.55f, .fences = 0, .buildings = 0, .vehicles = 0, .grass_patches = 1,
        .rgb = {
            COMMON_SURFACES,
            [SIM_MAT_GRASS]       = { C(62, 84, 40), C(92, 102, 52) },
            [SIM_MAT_DIRT]        = { C(84, 64, 46), C(66, 52, 40) },
            [SIM_MAT_GRAVEL]      = { C(112, 106, 98), C(86, 82, 76) },
            [SIM_MAT_LEAF_LITTER] = { C(118, 84, 50), C(150, 110, 62) },
            [SIM_MAT_MUD]         = { C(58, 48, 38), C(44, 38, 32) },
            [SIM_MAT_BARK]        = { C(76, 64, 54), C(52, 46, 40) },
            [SIM_MAT_FOLIAGE]     = { C(44, 72, 34), C(72, 96, 42) },
            [SIM_MAT_SCRUB]       = { C(104, 88, 72), C(132, 116, 94) },
            [SIM_MAT_TALL_GRASS]  = { C(104, 122, 56), C(140, 140, 78) },
            [SIM_MAT_ROCK]        = { C(104, 108, 98), C(82, 90, 74) },
        },
        .haze_min_m = 250.0f, .haze_max_m = 600.0f, .overcast_max = 0.6f,
    },
    [SIM_BIOME_SCRUB] = {
        .name = "scrub",
        .description = "dry straw-coloured scrubland on sandy dirt and gravel with dense dry scrub, "
                       "grey-green bushes, sandstone rocks and impassable tall-grass patches and barrier",
        .base_slope = 0.03f, .hinges = 3, .hinge_slope = 0.05f,
        .relief_m = 1.2f, .relief_wl_m = 120.0f, .ridged = 0.0f,
        .undul_m = 0.25f, .undul_wl_m = 16.0f, .bump_m = 0.05f, .bump_wl_m = 3.0f,
        .base_material = SIM_MAT_GRASS,
        .n_patches = 3,
        .patches = {
            { SIM_MAT_DIRT, 0.30f, 14.0f, 0.0f, 0.5f, 0.0f },
            { SIM_MAT_GRAVEL, 0.08f, 8.0f, -0.5f, 0.5f, 0.0f },
            { SIM_MAT_MUD, 0.01f, 6.0f, 2.0f, 0.0f, 0.0f },
        },
        .trail_material = SIM_MAT_DIRT, .trail_alt_material = SIM_MAT_DIRT, .trail_half_width = 1.5f,
        .road_material = SIM_MAT_DIRT, .road_half_width = 2.8f,
        .extra_paths = 2, .extra_path_material = SIM_MAT_DIRT, .extra_path_half_width = 1.5f,
        .edge_lining = 0.45f,
        .n_scatter = 5,
        .scatter = {
            { SIM_OBJ_SCRUB, 60.0f, 0.5f, 1.4f, 30.0f, 1.2f },
            { SIM_OBJ_BUSH, 12.0f, 0.6f, 1.3f, 40.0f, 1.0f },
            { SIM_OBJ_ROCK, 14.0f, 0.3f, 1.2f, 40.0f, 1.5f },
            { SIM_OBJ_TREE, 2.0f, 5.0f, 9.0f, 80.0f, 1.0f },
            { SIM_OBJ_LOG, 0.5f, 1.5f, 4.0f, 0.0f, 0.0f },
        },
        .conifer_share = 0.0f, .fences = 1, .buildings = 0, .vehicles = 0, .grass_patches = 10,
        .rgb = {
            COMMON_SURFACES,
            [SIM_MAT_GRASS]       = { C(158, 142, 94), C(122, 120, 72) },
            [SIM_MAT_DIRT]        = { C(176, 150, 116), C(148, 124, 96) },
            [SIM_MAT_GRAVEL]      = { C(170, 160, 146), C(136, 126, 112) },
            [SIM_MAT_LEAF_LITTER] = { C(140, 118, 84), C(112, 94, 68) },
            [SIM_MAT_MUD]         = { C(112, 92, 72), C(90, 74, 58) },
            [SIM_MAT_BARK]        = { C(108, 96, 84), C(80, 72, 64) },
            [SIM_MAT_FOLIAGE]     = { C(96, 106, 66), C(122, 126, 84) },
            [SIM_MAT_SCRUB]       = { C(126, 108, 86), C(164, 148, 120) },
            [SIM_MAT_TALL_GRASS]  = { C(176, 160, 100), C(136, 140, 74) },
            [SIM_MAT_ROCK]        = { C(178, 150, 118), C(146, 122, 98) },
        },
        .haze_min_m = 800.0f, .haze_max_m = 2000.0f, .overcast_max = 0.2f,
    },
    [SIM_BIOME_PARK] = {
        .name = "park",
        .description = "flat mown lawns crossed by paved roads, with brick buildings, parked cars, "
                       "rows and groves of trees, ornamental bushes, fences and leaf litter under the trees",
        .base_slope = 0.02f, .hinges = 3, .hinge_slope = 0.04f,
        .relief_m = 0.8f, .relief_wl_m = 120.0f, .ridged = 0.0f,
        .undul_m = 0.2f, .undul_wl_m = 20.0f, .bump_m = 0.03f, .bump_wl_m = 4.0f,
        .base_material = SIM_MAT_GRASS,
        .n_patches = 4,
        .patches = {
            { SIM_MAT_LEAF_LITTER, 0.05f, 6.0f, 0.0f, 0.0f, 3.0f },
            { SIM_MAT_DIRT, 0.03f, 6.0f, 0.0f, 0.0f, 0.0f },
            { SIM_MAT_GRAVEL, 0.02f, 6.0f, 0.0f, 0.0f, 0.0f },
            { SIM_MAT_MUD, 0.01f, 4.0f, 2.0f, 0.0f, 0.0f },
        },
        .trail_material = SIM_MAT_PAVEMENT, .trail_alt_material = SIM_MAT_PAVEMENT, .trail_half_width = 3.2f,
        .road_material = SIM_MAT_PAVEMENT, .road_half_width = 3.2f,
        .extra_paths = 3, .extra_path_material = SIM_MAT_PAVEMENT, .extra_path_half_width = 3.0f,
        .edge_lining = 0.0f,
        .n_scatter = 4,
        .scatter = {
            { SIM_OBJ_TREE, 7.0f, 8.0f, 15.0f, 50.0f, 1.0f },
            { SIM_OBJ_BUSH, 8.0f, 0.5f, 1.0f, 30.0f, 1.5f },
            { SIM_OBJ_ROCK, 1.0f, 0.3f, 0.7f, 0.0f, 0.0f },
            { SIM_OBJ_LOG, 0.2f, 2.0f, 4.0f, 0.0f, 0.0f },
        },
        .conifer_share = 0.2f, .fences = 4, .buildings = 10, .vehicles = 30, .grass_patches = 1,
        .rgb = {
            COMMON_SURFACES,
            [SIM_MAT_GRASS]       = { C(78, 128, 50), C(106, 146, 60) },
            [SIM_MAT_DIRT]        = { C(126, 106, 82), C(104, 88, 68) },
            [SIM_MAT_GRAVEL]      = { C(152, 148, 140), C(120, 116, 110) },
            [SIM_MAT_LEAF_LITTER] = { C(140, 104, 56), C(112, 80, 46) },
            [SIM_MAT_MUD]         = { C(80, 64, 48), C(62, 52, 40) },
            [SIM_MAT_BARK]        = { C(96, 84, 72), C(66, 58, 50) },
            [SIM_MAT_FOLIAGE]     = { C(64, 110, 44), C(96, 136, 56) },
            [SIM_MAT_SCRUB]       = { C(112, 100, 82), C(142, 128, 104) },
            [SIM_MAT_TALL_GRASS]  = { C(120, 140, 64), C(158, 156, 92) },
            [SIM_MAT_ROCK]        = { C(150, 150, 144), C(120, 120, 116) },
        },
        .haze_min_m = 700.0f, .haze_max_m = 1500.0f, .overcast_max = 0.4f,
    },
    [SIM_BIOME_HILLS] = {
        .name = "hills",
        .description = "steep olive-brown grassy hills with gravel on the slopes, mud in the valleys, "
                       "rock outcrops, conifers and bushes, and a gravel track over the crests",
        .base_slope = 0.05f, .hinges = 6, .hinge_slope = 0.09f,
        .relief_m = 9.0f, .relief_wl_m = 140.0f, .ridged = 0.4f,
        .undul_m = 0.6f, .undul_wl_m = 18.0f, .bump_m = 0.08f, .bump_wl_m = 3.0f,
        .base_material = SIM_MAT_GRASS,
        .n_patches = 4,
        .patches = {
            { SIM_MAT_GRAVEL, 0.12f, 10.0f, -0.5f, 2.0f, 0.0f },
            { SIM_MAT_DIRT, 0.10f, 10.0f, 0.0f, 0.5f, 0.0f },
            { SIM_MAT_MUD, 0.04f, 8.0f, 2.0f, -1.0f, 0.0f },
            { SIM_MAT_LEAF_LITTER, 0.02f, 5.0f, 0.0f, 0.0f, 2.5f },
        },
        .trail_material = SIM_MAT_GRAVEL, .trail_alt_material = SIM_MAT_DIRT, .trail_half_width = 1.5f,
        .road_material = SIM_MAT_GRAVEL, .road_half_width = 2.6f,
        .extra_paths = 2, .extra_path_material = SIM_MAT_DIRT, .extra_path_half_width = 1.3f,
        .edge_lining = 0.1f,
        .n_scatter = 5,
        .scatter = {
            { SIM_OBJ_ROCK, 22.0f, 0.3f, 1.6f, 35.0f, 2.0f },
            { SIM_OBJ_BUSH, 8.0f, 0.6f, 1.3f, 40.0f, 1.0f },
            { SIM_OBJ_TREE, 5.0f, 6.0f, 14.0f, 70.0f, 1.5f },
            { SIM_OBJ_SCRUB, 8.0f, 0.5f, 1.1f, 30.0f, 1.0f },
            { SIM_OBJ_LOG, 0.5f, 2.0f, 5.0f, 0.0f, 0.0f },
        },
        .conifer_share = 0.7f, .fences = 2, .buildings = 0, .vehicles = 0, .grass_patches = 3,
        .rgb = {
            COMMON_SURFACES,
            [SIM_MAT_GRASS]       = { C(182, 154, 88), C(150, 136, 74) },
            [SIM_MAT_DIRT]        = { C(136, 100, 72), C(110, 82, 60) },
            [SIM_MAT_GRAVEL]      = { C(122, 116, 110), C(96, 92, 88) },
            [SIM_MAT_LEAF_LITTER] = { C(112, 88, 56), C(88, 68, 46) },
            [SIM_MAT_MUD]         = { C(74, 60, 46), C(58, 48, 38) },
            [SIM_MAT_BARK]        = { C(100, 74, 58), C(70, 54, 44) },
            [SIM_MAT_FOLIAGE]     = { C(52, 76, 44), C(76, 96, 52) },
            [SIM_MAT_SCRUB]       = { C(116, 100, 80), C(146, 130, 104) },
            [SIM_MAT_TALL_GRASS]  = { C(150, 142, 82), C(118, 124, 64) },
            [SIM_MAT_ROCK]        = { C(126, 122, 118), C(98, 96, 94) },
        },
        .haze_min_m = 1000.0f, .haze_max_m = 2500.0f, .overcast_max = 0.3f,
    },
};

/* The closed-loop test world (sim_biome.h: not counted among the biomes):
 * meadow's grass and palette on nearly flat ground, no scatter, no paths,
 * little haze and hardly a cloud.  Its only obstacles are the wall of its
 * course (sim_course.c). */
static const sim_biome_params_t k_lab = {
    .name = "lab",
    .description = "the closed-loop test world: flat meadow grass in good light, a wall of rocks "
                   "across a 28 m course and nothing else",
    .base_slope = 0.005f, .hinges = 0, .hinge_slope = 0.0f,
    .relief_m = 0.15f, .relief_wl_m = 120.0f, .ridged = 0.0f,
    .undul_m = 0.04f, .undul_wl_m = 14.0f, .bump_m = 0.02f, .bump_wl_m = 3.0f,
    .base_material = SIM_MAT_GRASS,
    .n_patches = 1,
    .patches = {
        { SIM_MAT_DIRT, 0.03f, 8.0f, 0.0f, 0.0f, 0.0f },
    },
    .trail_material = SIM_MAT_DIRT, .trail_alt_material = SIM_MAT_GRASS, .trail_half_width = 1.3f,
    .road_material = SIM_MAT_DIRT, .road_half_width = 2.6f,
    .extra_paths = 0, .extra_path_material = SIM_MAT_DIRT, .extra_path_half_width = 1.2f,
    .edge_lining = 0.0f,
    .n_scatter = 0,
    .conifer_share = 0.0f, .fences = 0, .buildings = 0, .vehicles = 0, .grass_patches = 0,
    .rgb = {
        MEADOW_SURFACES
    },
    .haze_min_m = 1500.0f, .haze_max_m = 2500.0f, .overcast_max = 0.1f,
};

uint32_t sim_biome_count(void) { return SIM_BIOME_COUNT; }

const sim_biome_params_t *sim_biome_params(sim_biome_t b)
{
    if (b == SIM_BIOME_LAB) return &k_lab;
    if ((int)b < 0 || b >= SIM_BIOME_COUNT) return NULL;
    return &k_biomes[b];
}

const char *sim_biome_name(sim_biome_t b)
{
    const sim_biome_params_t *p = sim_biome_params(b);
    return p ? p->name : NULL;
}

const char *sim_biome_description(sim_biome_t b)
{
    const sim_biome_params_t *p = sim_biome_params(b);
    return p ? p->description : NULL;
}

lrv_status_t sim_biome_from_name(const char *name, sim_biome_t *out)
{
    int b;
    if (!name || !out) return LRV_ERR_ARG;
    for (b = 0; b < SIM_BIOME_COUNT; b++) {
        if (strcmp(name, k_biomes[b].name) == 0) {
            *out = (sim_biome_t)b;
            return LRV_OK;
        }
    }
    if (strcmp(name, k_lab.name) == 0) {
        *out = SIM_BIOME_LAB;
        return LRV_OK;
    }
    return LRV_ERR_NOT_FOUND;
}
