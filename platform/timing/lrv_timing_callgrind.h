/* lrv_timing_callgrind.h - counts the instructions of one timing step by
 * running `<self> --once NAME` under valgrind's callgrind.
 *
 * The command is
 *     valgrind --tool=callgrind --collect-atstart=no
 *              --toggle-collect=lrv_timing_step_once --compress-strings=no
 *              --callgrind-out-file=<tmp> <self> --once NAME
 * with LD_BIND_NOW=1 in the child's environment, so lazy symbol binding
 * (the dynamic linker's work on a function's first call) is done at load and
 * never lands in the count.  The child's stdout and stderr go to /dev/null.
 * The Ir total is read from the "totals:" line of the output (or "summary:"
 * when there is no totals line).  Functions of the allocator that appear in
 * the counted part (the malloc family, _int_free, mmap, brk; not free(NULL))
 * mean the step allocated or freed a block.
 */
#ifndef LRV_TIMING_CALLGRIND_H
#define LRV_TIMING_CALLGRIND_H

#include <stddef.h>
#include <stdint.h>

#include "lrv_status.h"

typedef struct {
    uint64_t ir;                      /* instructions of the step (Ir) */
    int allocates;                    /* an allocator function ran inside the step */
    char alloc_fn[32];                /* the first such function's name */
    char why[160];                    /* on error: what went wrong */
} lrv_callgrind_result_t;

/* Finds an executable "valgrind" on PATH; 1 and its path in buf if found. */
int lrv_callgrind_find(char *buf, size_t n);

/* Path of the running executable (/proc/self/exe, else argv0) into buf. */
void lrv_callgrind_self_exe(const char *argv0, char *buf, size_t n);

/* Runs the command above for entry `name`.  LRV_OK with out->ir set, or
 * LRV_ERR_IO (could not run, or the child failed) / LRV_ERR_FORMAT (no
 * total in the output) with out->why set. */
lrv_status_t lrv_callgrind_count(const char *valgrind, const char *self_exe, const char *name,
                                 lrv_callgrind_result_t *out);

/* Parses a callgrind output file (exposed for the self-check). */
lrv_status_t lrv_callgrind_parse(const char *path, lrv_callgrind_result_t *out);

#endif
