/* bands.c - the distance band table; see bands.h. */
#include "bands.h"

const band_t band_table[BAND_COUNT] = {
    { 4.0f, 11.0f, 6.7f },
    { 11.0f, 17.5f, 4.8797286f },
    { 17.5f, 27.8f, 3.5539927f },
    { 27.8f, 44.2f, 2.5884358f },
    { 44.2f, 70.4f, 1.8852036f },
    { 70.4f, 112.0f, 1.3730272f },
    { 112.0f, 1e30f, 1.0f },
};
