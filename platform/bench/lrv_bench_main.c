/* lrv_bench_main.c - lrv-bench: the rows of lrv_bench_table.c as one
 * Markdown table on stdout, lrv next to its reference; see lrv_bench.h. */
#include "bench/lrv_bench.h"
#include "timing/lrv_timing.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint64_t lrv_ns[LRV_BENCH_MAX_RUNS], ref_ns[LRV_BENCH_MAX_RUNS];

static void usage(FILE *f)
{
    fprintf(f,
        "usage: lrv-bench [--runs N] [--only TEXT]\n"
        "\n"
        "Benchmarks lrv's implementations against reference ones on the same fixed\n"
        "inputs, one thread, and prints one Markdown table: per row the median time\n"
        "of each over N runs (lrv and reference alternate), MB/s of payload\n"
        "(MB = 10^6 bytes), the ratio of lrv's time to the reference's, and notes\n"
        "(result checks, stored sizes).  Rows: platform/bench/lrv_bench_table.c.\n"
        "\n"
        "  --runs N     timed runs per implementation, %u..%u (default %u)\n"
        "  --only TEXT  only rows whose name contains TEXT\n"
        "  --help       this text\n"
        "\n"
        "Exit status: 0 ok, 1 a row failed or its results disagree with the reference,\n"
        "2 usage.  Speed never fails.\n",
        (unsigned)LRV_BENCH_MIN_RUNS, (unsigned)LRV_BENCH_MAX_RUNS, (unsigned)LRV_BENCH_DEFAULT_RUNS);
}

static double mb_per_s(uint64_t bytes, double ms)
{
    return ms > 0.0 ? (double)bytes / (ms * 1e-3) / 1e6 : 0.0;
}

static lrv_status_t timed(const lrv_bench_impl_t *impl, void *ctx, uint64_t *ns)
{
    uint64_t t0 = lrv_timing_now_ns();
    lrv_status_t st = impl->run(ctx);
    *ns = lrv_timing_now_ns() - t0;
    return st;
}

/* Runs one row and prints it; 0 if it failed. */
static int bench_row(const lrv_bench_entry_t *e, uint32_t runs)
{
    void *ctx = NULL;
    lrv_timing_stats_t ls, rs;
    char note[256] = "";
    const char *fail = NULL;
    int has_ref = e->ref.run != NULL;
    uint64_t dummy;
    uint32_t i;
    lrv_status_t st;
    fprintf(stderr, "lrv-bench: %s ...\n", e->name);
    st = e->setup(&ctx);
    if (st != LRV_OK) {
        printf("| %s | %s | %s | setup failed: %s | | | | | | |\n", e->name, e->unit,
               e->lrv.label, lrv_status_str(st));
        return 0;
    }
    /* Warm-up: caches, page cache, lazily bound symbols. */
    st = timed(&e->lrv, ctx, &dummy);
    if (st == LRV_OK && has_ref)
        st = timed(&e->ref, ctx, &dummy);
    for (i = 0; i < runs && st == LRV_OK; i++) {
        st = timed(&e->lrv, ctx, &lrv_ns[i]);
        if (st != LRV_OK) {
            fail = e->lrv.label;
            break;
        }
        if (has_ref && (st = timed(&e->ref, ctx, &ref_ns[i])) != LRV_OK)
            fail = e->ref.label;
    }
    if (st == LRV_OK && e->check)
        st = e->check(ctx, note, sizeof note);
    else if (st != LRV_OK)
        snprintf(note, sizeof note, "%s failed: %s", fail ? fail : "warm-up", lrv_status_str(st));
    e->teardown(ctx);
    if (i < runs) {
        printf("| %s | %s | %s | - | - | %s | - | - | - | %s |\n", e->name, e->unit, e->lrv.label,
               has_ref ? e->ref.label : "-", note);
        return 0;
    }
    lrv_timing_stats(lrv_ns, runs, &ls);
    printf("| %s | %s | %s | %.3f | ", e->name, e->unit, e->lrv.label, ls.median_ms);
    if (e->bytes_per_run) printf("%.1f | ", mb_per_s(e->bytes_per_run, ls.median_ms));
    else printf("- | ");
    if (has_ref) {
        lrv_timing_stats(ref_ns, runs, &rs);
        printf("%s | %.3f | ", e->ref.label, rs.median_ms);
        if (e->bytes_per_run) printf("%.1f | ", mb_per_s(e->bytes_per_run, rs.median_ms));
        else printf("- | ");
        {
            /* two decimals; two significant digits below 0.1 (a fixed-point
             * kernel against a float twin is far below 1) */
            const double ratio = rs.median_ms > 0.0 ? ls.median_ms / rs.median_ms : 0.0;
            printf(ratio >= 0.1 || ratio == 0.0 ? "%.2f | " : "%.2g | ", ratio);
        }
    } else {
        printf("- | - | - | - | ");
    }
    printf("%s |\n", note);
    fflush(stdout);
    return st == LRV_OK;
}

int main(int argc, char **argv)
{
    uint32_t runs = LRV_BENCH_DEFAULT_RUNS;
    const char *only = NULL;
    char machine[256];
    size_t k;
    int i, ok = 1, shown = 0;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc) {
            char *end;
            unsigned long v = strtoul(argv[++i], &end, 10);
            if (*end || v < LRV_BENCH_MIN_RUNS || v > LRV_BENCH_MAX_RUNS) {
                fprintf(stderr, "lrv-bench: --runs wants %u..%u\n", (unsigned)LRV_BENCH_MIN_RUNS,
                        (unsigned)LRV_BENCH_MAX_RUNS);
                return 2;
            }
            runs = (uint32_t)v;
        } else if (strcmp(argv[i], "--only") == 0 && i + 1 < argc) {
            only = argv[++i];
        } else {
            fprintf(stderr, "lrv-bench: bad argument '%s'\n\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    lrv_timing_machine(machine, sizeof machine);
    printf("lrv-bench: %s; one thread, medians of %u runs, lrv and reference alternating; "
           "MB = 10^6 B.\n\n", machine, (unsigned)runs);
    printf("| benchmark | one run | lrv | median ms | MB/s | reference | median ms | MB/s "
           "| lrv/ref time | notes |\n");
    printf("|---|---|---|---:|---:|---|---:|---:|---:|---|\n");
    fflush(stdout);
    for (k = 0; k < lrv_bench_table_count; k++) {
        if (only && !strstr(lrv_bench_table[k].name, only))
            continue;
        shown++;
        if (!bench_row(&lrv_bench_table[k], runs))
            ok = 0;
    }
    if (only && shown == 0) {
        fprintf(stderr, "lrv-bench: no row matches '%s'\n", only);
        return 2;
    }
    return ok ? 0 : 1;
}
