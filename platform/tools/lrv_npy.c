/* lrv_npy.c - .npy writer and reader; see lrv_npy.h. */
#include "lrv_npy.h"

#include <errno.h>
#include <stdlib.h>

#define PROG "lrv-dataset"

/* ---- writer ------------------------------------------------------------------ */

/* The 128-byte header of a with its current row count. */
static int npy_header(const lrv_npy_t *a, char hdr[LRV_NPY_HEADER_BYTES])
{
    char dict[LRV_NPY_HEADER_BYTES];
    char shape[96];
    int k = snprintf(shape, sizeof shape, "(%ld,", a->n);
    for (int i = 0; i < a->type.nt; i++)
        k += snprintf(shape + k, sizeof shape - (size_t)k, "%s%d", i ? ", " : " ", a->type.t[i]);
    if (a->type.nt > 0) shape[k++] = ')', shape[k] = 0;
    else snprintf(shape + k, sizeof shape - (size_t)k, ")");
    const int len = snprintf(dict, sizeof dict, "{'descr': '%s', 'fortran_order': False, 'shape': %s, }",
                             a->type.descr, shape);
    const int body = LRV_NPY_HEADER_BYTES - 10;   /* magic 6, version 2, header length 2 */
    if (len < 0 || len + 1 > body) return -1;
    memcpy(hdr, "\x93NUMPY\x01\x00", 8);
    hdr[8] = (char)(body & 0xff);
    hdr[9] = (char)(body >> 8);
    memset(hdr + 10, ' ', (size_t)body);
    memcpy(hdr + 10, dict, (size_t)len);
    hdr[LRV_NPY_HEADER_BYTES - 1] = '\n';
    return 0;
}

int lrv_npy_create(lrv_npy_t *a, const char *path, const lrv_npy_type_t *type)
{
    memset(a, 0, sizeof *a);
    snprintf(a->path, sizeof a->path, "%s", path);
    a->type = *type;
    a->item_bytes = type->elem;
    for (int i = 0; i < type->nt; i++) a->item_bytes *= (size_t)type->t[i];
    a->f = fopen(a->path, "wb");
    if (!a->f) {
        fprintf(stderr, PROG ": cannot create %s: %s\n", a->path, strerror(errno));
        return -1;
    }
    char hdr[LRV_NPY_HEADER_BYTES];
    if (npy_header(a, hdr) || fwrite(hdr, 1, sizeof hdr, a->f) != sizeof hdr) {
        fprintf(stderr, PROG ": cannot write %s\n", a->path);
        return -1;
    }
    return 0;
}

int lrv_npy_row(lrv_npy_t *a, const void *row)
{
    if (fwrite(row, 1, a->item_bytes, a->f) != a->item_bytes) {
        fprintf(stderr, PROG ": cannot write %s: %s\n", a->path, strerror(errno));
        return -1;
    }
    a->n++;
    return 0;
}

int lrv_npy_close(lrv_npy_t *a)
{
    char hdr[LRV_NPY_HEADER_BYTES];
    int bad = !a->f;
    if (!bad) {
        bad = npy_header(a, hdr) || fseek(a->f, 0, SEEK_SET) || fwrite(hdr, 1, sizeof hdr, a->f) != sizeof hdr;
        bad |= fclose(a->f) != 0;
        a->f = NULL;
    }
    if (bad) fprintf(stderr, PROG ": cannot finish %s\n", a->path);
    return bad ? -1 : 0;
}

/* ---- reader ------------------------------------------------------------------ */

typedef enum { RD_OK = 0, RD_QUIET, RD_TRUNC, RD_BAD, RD_NOMEM } rd_status_t;

/* Magic, version and header length; the file is left at the header. */
static rd_status_t read_preamble(FILE *f, const char *path, size_t *hlen)
{
    uint8_t pre[12];
    if (fread(pre, 1, 10, f) != 10 || memcmp(pre, "\x93NUMPY", 6)) {
        fprintf(stderr, PROG ": %s: not a .npy file\n", path);
        return RD_QUIET;
    }
    if (pre[6] == 1) {
        *hlen = (size_t)pre[8] | ((size_t)pre[9] << 8);
    } else if (pre[6] == 2 || pre[6] == 3) {
        if (fread(pre + 10, 1, 2, f) != 2) return RD_TRUNC;
        *hlen = (size_t)pre[8] | ((size_t)pre[9] << 8) | ((size_t)pre[10] << 16) | ((size_t)pre[11] << 24);
        if (*hlen > 1u << 20) return RD_BAD;
    } else {
        fprintf(stderr, PROG ": %s: .npy version %d.%d is not supported\n", path, pre[6], pre[7]);
        return RD_QUIET;
    }
    return RD_OK;
}

/* The shape tuple after "'shape':" into a->ndim, shape, count. */
static rd_status_t parse_shape(const char *sh, lrv_npy_in_t *a)
{
    sh = strchr(sh, '(');
    if (!sh) return RD_BAD;
    sh++;
    a->count = 1;
    for (;;) {
        while (*sh == ' ' || *sh == ',') sh++;
        if (*sh == ')') break;
        char *end;
        long v = strtol(sh, &end, 10);
        if (end == sh || v < 0 || a->ndim >= 4) return RD_BAD;
        a->shape[a->ndim++] = v;
        if (v > 0 && a->count > (1L << 40) / v) return RD_BAD;
        a->count *= v;
        sh = end;
    }
    return RD_OK;
}

/* The header dictionary: descr, fortran_order (must be False), shape. */
static rd_status_t parse_dict(const char *hdr, const char *path, lrv_npy_in_t *a)
{
    const char *d = strstr(hdr, "'descr':");
    const char *fo = strstr(hdr, "'fortran_order':");
    const char *sh = strstr(hdr, "'shape':");
    if (!d || !fo || !sh) return RD_BAD;
    d = strchr(d + 8, '\'');
    if (!d) return RD_BAD;
    const char *e = strchr(d + 1, '\'');
    if (!e || e - d - 1 >= (long)sizeof a->descr) return RD_BAD;
    memcpy(a->descr, d + 1, (size_t)(e - d - 1));
    fo += 16;
    while (*fo == ' ') fo++;
    if (strncmp(fo, "False", 5)) {
        fprintf(stderr, PROG ": %s: Fortran order is not supported\n", path);
        return RD_QUIET;
    }
    return parse_shape(sh, a);
}

/* Bytes of one element of a supported dtype, 0 for another. */
static size_t elem_size(const char *descr)
{
    if (!strcmp(descr, "|u1") || !strcmp(descr, "<u1") || !strcmp(descr, "u1")) return 1;
    if (!strcmp(descr, "<u4")) return 4;
    if (!strcmp(descr, "<i2")) return 2;
    return 0;
}

/* Header and data of an open file into a. */
static rd_status_t read_body(FILE *f, const char *path, lrv_npy_in_t *a)
{
    size_t hlen;
    rd_status_t st = read_preamble(f, path, &hlen);
    if (st != RD_OK) return st;
    char *hdr = malloc(hlen + 1);
    if (!hdr) return RD_NOMEM;
    st = fread(hdr, 1, hlen, f) != hlen ? RD_TRUNC : RD_OK;
    if (st == RD_OK) {
        hdr[hlen] = 0;
        st = parse_dict(hdr, path, a);
    }
    free(hdr);
    if (st != RD_OK) return st;
    const size_t elem = elem_size(a->descr);
    if (!elem) {
        fprintf(stderr, PROG ": %s: dtype '%s' is not supported here (uint8, little-endian int16 or uint32)\n", path,
                a->descr);
        return RD_QUIET;
    }
    a->data = malloc((size_t)a->count * elem + 1);
    if (!a->data) return RD_NOMEM;
    if (fread(a->data, elem, (size_t)a->count, f) != (size_t)a->count) return RD_TRUNC;
    return RD_OK;
}

int lrv_npy_read(const char *path, lrv_npy_in_t *a)
{
    memset(a, 0, sizeof *a);
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, PROG ": cannot open %s: %s\n", path, strerror(errno));
        return -1;
    }
    const rd_status_t st = read_body(f, path, a);
    fclose(f);
    if (st == RD_TRUNC) fprintf(stderr, PROG ": %s: truncated\n", path);
    else if (st == RD_BAD) fprintf(stderr, PROG ": %s: malformed .npy header\n", path);
    else if (st == RD_NOMEM) fprintf(stderr, PROG ": %s: out of memory\n", path);
    if (st != RD_OK) lrv_npy_in_free(a);
    return st == RD_OK ? 0 : -1;
}

void lrv_npy_in_free(lrv_npy_in_t *a)
{
    free(a->data);
    a->data = NULL;
}
