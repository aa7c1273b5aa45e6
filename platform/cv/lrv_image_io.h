/* lrv_image_io.h - image files in and out, through OpenCV (host only).
 *
 * A thin extern "C" shim so that C code never sees OpenCV types.  Pixels are
 * row-major, top row first, RGB in that byte order.  Write functions create
 * or replace the file; read functions fill caller-owned buffers of the given
 * capacity and return the size found. */
#ifndef LRV_IMAGE_IO_H
#define LRV_IMAGE_IO_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_status.h"

#ifdef __cplusplus
extern "C" {
#endif

lrv_status_t lrv_png_write_rgb8(const char *path, int width, int height, const uint8_t *rgb);
lrv_status_t lrv_png_write_gray8(const char *path, int width, int height, const uint8_t *gray);
lrv_status_t lrv_png_write_gray16(const char *path, int width, int height, const uint16_t *gray);
/* Reads any image OpenCV reads into rgb (3 bytes/pixel, cap bytes). */
lrv_status_t lrv_image_read_rgb8(const char *path, uint8_t *rgb, size_t cap, int *width, int *height);
/* Reads a single-channel 8- or 16-bit image as uint16 (cap pixels). */
lrv_status_t lrv_image_read_gray16(const char *path, uint16_t *gray, size_t cap, int *width, int *height);

#ifdef __cplusplus
}
#endif

#endif
