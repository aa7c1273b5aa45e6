/* sim_scene.c - scene ownership. */
#include "sim/sim_scene.h"

#include <stdlib.h>
#include <string.h>

void sim_scene_free(sim_scene_t *s)
{
    int m;
    if (!s)
        return;
    free(s->vertices);
    free(s->indices);
    free(s->batches);
    for (m = 0; m < SIM_MAT_COUNT; m++)
        free(s->textures[m].rgba);
    memset(s, 0, sizeof *s);
}
