/* lrv_middlebury.c - see lrv_middlebury.h. */
#include "eval/lrv_middlebury.h"
#include "cv/lrv_image_io.h"

#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

static uint16_t scratch[LRV_MB_MAX_W * LRV_MB_MAX_H];

lrv_status_t lrv_mb_load(const char *dir, const char *name, lrv_mb_pair_t *p)
{
    char path[1024];
    int w, h, i;
    lrv_status_t st;
    if (!dir || !name || !p)
        return LRV_ERR_ARG;
    snprintf(path, sizeof path, "%s/%s_left.png", dir, name);
    if ((st = lrv_image_read_rgb8(path, p->left, sizeof p->left, &p->width, &p->height)) != LRV_OK)
        return st;
    snprintf(path, sizeof path, "%s/%s_right.png", dir, name);
    if ((st = lrv_image_read_rgb8(path, p->right, sizeof p->right, &w, &h)) != LRV_OK)
        return st;
    if (w != p->width || h != p->height)
        return LRV_ERR_SIZE;
    snprintf(path, sizeof path, "%s/%s_gt.png", dir, name);
    if ((st = lrv_image_read_gray16(path, scratch, sizeof scratch / sizeof scratch[0], &w, &h)) != LRV_OK)
        return st;
    if (w != p->width || h != p->height)
        return LRV_ERR_SIZE;
    for (i = 0; i < w * h; i++)
        p->gt_disp[i] = (float)scratch[i];   /* whole pixels, 0 = unknown */
    snprintf(path, sizeof path, "%s/%s_mask.png", dir, name);
    if ((st = lrv_image_read_gray16(path, scratch, sizeof scratch / sizeof scratch[0], &w, &h)) != LRV_OK)
        return st;
    if (w != p->width || h != p->height)
        return LRV_ERR_SIZE;
    for (i = 0; i < w * h; i++)
        p->mask[i] = scratch[i] != 0;
    return LRV_OK;
}

const char *lrv_mb_dir(void)
{
    static char path[1024];
    struct stat sb;
    const char *d = getenv("LRV_DATA");
    snprintf(path, sizeof path, "%s/middlebury", d ? d : "../shared/data");
    return stat(path, &sb) == 0 && S_ISDIR(sb.st_mode) ? path : NULL;
}
