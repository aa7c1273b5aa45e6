/* lrv_timing_main.c - lrv-timing: the timing-budget report of every entry in
 * the registry (lrv_timing_registry.c).  See --help and lrv_timing.h. */
#include "timing/lrv_timing.h"
#include "timing/lrv_timing_callgrind.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SELFTEST_MIN_RATIO 1.98
#define SELFTEST_MAX_RATIO 2.02

static void usage(FILE *f)
{
    fprintf(f,
        "usage: lrv-timing --list | --run NAME | --once NAME | --selftest\n"
        "       lrv-timing --report FILE [--no-callgrind]\n"
        "\n"
        "Timing budget of lrv's kernels against the 100 ms fast loop and the 500 ms\n"
        "slow loop, on fixed deterministic inputs (platform/timing/lrv_timing_registry.c).\n"
        "\n"
        "  --list           entries: name, loop, budget, timed runs, what one step does\n"
        "  --run NAME       setup, warm-up, timed steps (CLOCK_MONOTONIC), teardown;\n"
        "                   prints median, p99 and max in ms\n"
        "  --once NAME      setup, exactly one step inside the noinline function\n"
        "                   " LRV_TIMING_STEP_SYMBOL "(), teardown: for\n"
        "                   valgrind --tool=callgrind --toggle-collect=" LRV_TIMING_STEP_SYMBOL "\n"
        "  --selftest       checks that callgrind counts the step alone: Ir of a step of\n"
        "                   2N bytes over one of N must be 2 (setup and teardown are heavy)\n"
        "  --report FILE    every entry: wall-time statistics, then callgrind's Ir of one\n"
        "                   step (a run of `valgrind ... lrv-timing --once NAME`), written\n"
        "                   as a Markdown table with each median's share of its loop\n"
        "                   budget; progress on stderr, one line per entry\n"
        "  --no-callgrind   with --report: skip the valgrind runs\n"
        "  --help           this text\n"
        "\n"
        "Exit status: 0 ok; 1 an entry failed, a step allocated, or the self-check\n"
        "failed; 2 usage.  Never fails on speed.  A missing valgrind is reported in the\n"
        "table, not an error.\n");
}

static const lrv_timing_entry_t *find_or_complain(const char *name)
{
    const lrv_timing_entry_t *e = lrv_timing_find(name);
    if (!e)
        fprintf(stderr, "lrv-timing: no entry named '%s' (see --list)\n", name);
    return e;
}

static int cmd_list(void)
{
    size_t i;
    printf("%-30s %-5s %9s %5s  %s\n", "name", "loop", "budget", "runs", "one step");
    for (i = 0; i < lrv_timing_registry_count; i++) {
        const lrv_timing_entry_t *e = &lrv_timing_registry[i];
        printf("%-30s %-5s %6.0f ms %5u  %s\n", e->name, lrv_timing_loop_name(e->loop),
               lrv_timing_budget_ms(e->loop), (unsigned)e->runs, e->unit);
    }
    return 0;
}

static int cmd_run(const char *name)
{
    const lrv_timing_entry_t *e = find_or_complain(name);
    lrv_timing_stats_t s;
    const char *where;
    lrv_status_t st;
    if (!e)
        return 2;
    st = lrv_timing_measure(e, &s, &where);
    if (st != LRV_OK) {
        fprintf(stderr, "lrv-timing: %s: %s failed: %s\n", name, where ? where : "measure",
                lrv_status_str(st));
        return 1;
    }
    printf("%s (%s loop, budget %.0f ms): %u runs after %u warm-up: median %.4f ms, "
           "p99 %.4f ms, max %.4f ms, median is %.3f%% of the budget\n",
           e->name, lrv_timing_loop_name(e->loop), lrv_timing_budget_ms(e->loop),
           (unsigned)s.runs, (unsigned)LRV_TIMING_WARMUP(e->runs), s.median_ms, s.p99_ms,
           s.max_ms, 100.0 * s.median_ms / lrv_timing_budget_ms(e->loop));
    return 0;
}

static int cmd_once(const char *name)
{
    const lrv_timing_entry_t *e = find_or_complain(name);
    lrv_status_t st;
    if (!e)
        return 2;
    st = lrv_timing_once(e);
    if (st != LRV_OK) {
        fprintf(stderr, "lrv-timing: --once %s: %s\n", name, lrv_status_str(st));
        return 1;
    }
    return 0;
}

/* ---- callgrind self-check ---------------------------------------------------- */

typedef struct {
    int ran, ok;
    uint64_t ir_n, ir_2n;
    double ratio;
    char why[200];
} selftest_t;

static void run_selftest(const char *valgrind, const char *self, selftest_t *t)
{
    lrv_callgrind_result_t a, b;
    memset(t, 0, sizeof *t);
    t->ran = 1;
    if (lrv_callgrind_count(valgrind, self, lrv_timing_selftest[0].name, &a) != LRV_OK) {
        snprintf(t->why, sizeof t->why, "%s", a.why);
        return;
    }
    if (lrv_callgrind_count(valgrind, self, lrv_timing_selftest[1].name, &b) != LRV_OK) {
        snprintf(t->why, sizeof t->why, "%s", b.why);
        return;
    }
    t->ir_n = a.ir;
    t->ir_2n = b.ir;
    t->ratio = a.ir ? (double)b.ir / (double)a.ir : 0.0;
    t->ok = t->ratio >= SELFTEST_MIN_RATIO && t->ratio <= SELFTEST_MAX_RATIO
            && !a.allocates && !b.allocates;
    if (!t->ok)
        snprintf(t->why, sizeof t->why, "Ir(2N)/Ir(N) = %.4f, want %.2f..%.2f%s", t->ratio,
                 SELFTEST_MIN_RATIO, SELFTEST_MAX_RATIO,
                 a.allocates || b.allocates ? "; allocator seen in a step" : "");
}

static int cmd_selftest(const char *argv0)
{
    char valgrind[512], self[1024];
    selftest_t t;
    if (!lrv_callgrind_find(valgrind, sizeof valgrind)) {
        fprintf(stderr, "lrv-timing: --selftest needs valgrind on PATH\n");
        return 1;
    }
    lrv_callgrind_self_exe(argv0, self, sizeof self);
    run_selftest(valgrind, self, &t);
    if (!t.ok) {
        fprintf(stderr, "lrv-timing: self-check FAILED: %s\n", t.why);
        return 1;
    }
    printf("self-check ok: Ir(N) = %llu, Ir(2N) = %llu, ratio %.4f: callgrind counts the "
           "step alone\n", (unsigned long long)t.ir_n, (unsigned long long)t.ir_2n, t.ratio);
    return 0;
}

/* ---- report ------------------------------------------------------------------ */

typedef enum { CG_SKIPPED, CG_MISSING, CG_OK, CG_FAILED } cg_state_t;

typedef struct {
    const lrv_timing_entry_t *e;
    lrv_status_t st;
    const char *failed_in;
    lrv_timing_stats_t s;
    cg_state_t cg_state;
    lrv_callgrind_result_t cg;
} row_t;

static void write_ir_cell(FILE *f, const row_t *r, const char *valgrind_note)
{
    switch (r->cg_state) {
    case CG_SKIPPED: fprintf(f, "not run (--no-callgrind)"); break;
    case CG_MISSING: fprintf(f, "n/a: %s", valgrind_note); break;
    case CG_FAILED:  fprintf(f, "failed: %s", r->cg.why); break;
    case CG_OK:
        fprintf(f, "%llu", (unsigned long long)r->cg.ir);
        if (r->cg.allocates)
            fprintf(f, " (step calls %s!)", r->cg.alloc_fn);
        break;
    }
}

/* The modules' own telemetry (lrv_telemetry.h) over each module entry's
 * warm-up and timed steps: what the flight code records of itself. */
static void write_telemetry(FILE *f, const row_t *rows, size_t n)
{
    size_t k, shown = 0;
    for (k = 0; k < n; k++) shown += rows[k].st == LRV_OK && rows[k].s.has_telemetry;
    if (!shown) return;
    fprintf(f, "\nModule telemetry: each module's own lrv_telemetry_t after the entry's warm-up and timed "
               "steps, timed by its cfg clock (CLOCK_MONOTONIC) around its step, against the period it was "
               "given.\n\n");
    fprintf(f, "| entry | module steps | last ms | worst ms | period ms | overruns | failed assertions |\n");
    fprintf(f, "|---|---:|---:|---:|---:|---:|---:|\n");
    for (k = 0; k < n; k++) {
        const lrv_telemetry_t *tl = &rows[k].s.telemetry;
        if (rows[k].st != LRV_OK || !rows[k].s.has_telemetry) continue;
        fprintf(f, "| `%s` | %u | %.3f | %.3f | %.0f | %u | %u |\n", rows[k].e->name, tl->steps,
                (double)tl->last_ns * 1e-6, (double)tl->worst_ns * 1e-6, (double)tl->period_ns * 1e-6, tl->overruns,
                tl->assert_failures);
    }
}

static int write_report(const char *path, const row_t *rows, size_t n, const selftest_t *t,
                        const char *valgrind_note)
{
    FILE *f = fopen(path, "w");
    char machine[256];
    size_t i;
    if (!f) {
        fprintf(stderr, "lrv-timing: cannot write %s\n", path);
        return 0;
    }
    lrv_timing_machine(machine, sizeof machine);

    fprintf(f, "# lrv timing budget\n\n");
    fprintf(f, "Machine: %s.\n\n", machine);
    fprintf(f, "Wall times are CLOCK_MONOTONIC per step, one thread, after a tenth of the runs "
               "(at least 2) as warm-up; p99 is the nearest-rank 99th percentile.  They are "
               "noisy on shared machines.  Callgrind Ir (instructions executed by one step, "
               "setup and teardown excluded) is repeatable: compare Ir across commits, wall "
               "times only against the budget.  Share = median / loop budget (fast loop "
               "%.0f ms, slow loop %.0f ms).\n\n", LRV_LOOP_FAST_BUDGET_MS, LRV_LOOP_SLOW_BUDGET_MS);
    fprintf(f, "| name | loop | budget ms | runs | median ms | p99 ms | max ms | callgrind Ir "
               "| share of budget | one step |\n");
    fprintf(f, "|---|---|---:|---:|---:|---:|---:|---:|---:|---|\n");
    for (i = 0; i < n; i++) {
        const row_t *r = &rows[i];
        double budget = lrv_timing_budget_ms(r->e->loop);
        fprintf(f, "| `%s` | %s | %.0f | %u | ", r->e->name, lrv_timing_loop_name(r->e->loop),
                budget, (unsigned)r->e->runs);
        if (r->st == LRV_OK)
            fprintf(f, "%.4f | %.4f | %.4f | ", r->s.median_ms, r->s.p99_ms, r->s.max_ms);
        else
            fprintf(f, "%s failed: %s | - | - | ", r->failed_in ? r->failed_in : "measure",
                    lrv_status_str(r->st));
        write_ir_cell(f, r, valgrind_note);
        if (r->st == LRV_OK)
            fprintf(f, " | %.3f %% | %s |\n", 100.0 * r->s.median_ms / budget, r->e->unit);
        else
            fprintf(f, " | - | %s |\n", r->e->unit);
    }
    fprintf(f, "\n");
    if (!t->ran)
        fprintf(f, "Callgrind self-check: not run (%s).\n", valgrind_note);
    else if (t->ok)
        fprintf(f, "Callgrind self-check: ok.  A step of N = 64 KiB of CRC counts %llu Ir, one "
                   "of 2N %llu Ir (ratio %.4f), with setup and teardown each doing 32 times "
                   "the larger step's work: the counts are the step alone.\n",
                (unsigned long long)t->ir_n, (unsigned long long)t->ir_2n, t->ratio);
    else
        fprintf(f, "Callgrind self-check: FAILED: %s.  The Ir column cannot be trusted.\n", t->why);
    write_telemetry(f, rows, n);
    if (fclose(f) != 0) {
        fprintf(stderr, "lrv-timing: error writing %s\n", path);
        return 0;
    }
    return 1;
}

static int cmd_report(const char *path, const char *argv0, int use_callgrind)
{
    char valgrind[512], self[1024];
    const char *valgrind_note = "valgrind not found on PATH";
    int have_vg = 0, bad = 0;
    size_t i, n = lrv_timing_registry_count;
    row_t *rows = calloc(n ? n : 1u, sizeof *rows);
    selftest_t t;
    uint64_t t0 = lrv_timing_now_ns();
    if (!rows) {
        fprintf(stderr, "lrv-timing: out of memory\n");
        return 1;
    }
    memset(&t, 0, sizeof t);
    if (use_callgrind) {
        have_vg = lrv_callgrind_find(valgrind, sizeof valgrind);
        lrv_callgrind_self_exe(argv0, self, sizeof self);
    } else {
        valgrind_note = "--no-callgrind";
    }
    if (use_callgrind && !have_vg)
        fprintf(stderr, "lrv-timing: valgrind not found on PATH: no instruction counts\n");
    for (i = 0; i < n; i++) {
        row_t *r = &rows[i];
        r->e = &lrv_timing_registry[i];
        fprintf(stderr, "lrv-timing: [%zu/%zu] %-28s", i + 1, n, r->e->name);
        r->st = lrv_timing_measure(r->e, &r->s, &r->failed_in);
        if (r->st == LRV_OK)
            fprintf(stderr, " median %9.4f ms  p99 %9.4f ms", r->s.median_ms, r->s.p99_ms);
        else
            fprintf(stderr, " %s failed: %s", r->failed_in, lrv_status_str(r->st));
        if (!use_callgrind) {
            r->cg_state = CG_SKIPPED;
        } else if (!have_vg) {
            r->cg_state = CG_MISSING;
        } else if (lrv_callgrind_count(valgrind, self, r->e->name, &r->cg) == LRV_OK) {
            r->cg_state = CG_OK;
            fprintf(stderr, "  Ir %llu%s", (unsigned long long)r->cg.ir,
                    r->cg.allocates ? "  STEP ALLOCATES" : "");
        } else {
            r->cg_state = CG_FAILED;
            fprintf(stderr, "  callgrind failed: %s", r->cg.why);
        }
        fprintf(stderr, "\n");
        if (r->st != LRV_OK || r->cg_state == CG_FAILED || (r->cg_state == CG_OK && r->cg.allocates))
            bad = 1;
    }
    if (have_vg) {
        run_selftest(valgrind, self, &t);
        fprintf(stderr, "lrv-timing: callgrind self-check %s", t.ok ? "ok" : "FAILED");
        if (t.ok)
            fprintf(stderr, " (Ir ratio 2N/N %.4f)\n", t.ratio);
        else
            fprintf(stderr, ": %s\n", t.why);
        if (!t.ok)
            bad = 1;
    }
    if (!write_report(path, rows, n, &t, valgrind_note))
        bad = 1;
    else
        fprintf(stderr, "lrv-timing: wrote %s in %.1f s\n", path,
                (double)(lrv_timing_now_ns() - t0) * 1e-9);
    free(rows);
    return bad;
}

int main(int argc, char **argv)
{
    const char *report = NULL;
    int no_cg = 0, i;
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has_arg = i + 1 < argc;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--list") == 0) {
            return cmd_list();
        } else if (strcmp(a, "--run") == 0 && has_arg) {
            return cmd_run(argv[i + 1]);
        } else if (strcmp(a, "--once") == 0 && has_arg) {
            return cmd_once(argv[i + 1]);
        } else if (strcmp(a, "--selftest") == 0) {
            return cmd_selftest(argv[0]);
        } else if (strcmp(a, "--report") == 0 && has_arg) {
            report = argv[++i];
        } else if (strcmp(a, "--no-callgrind") == 0) {
            no_cg = 1;
        } else {
            fprintf(stderr, "lrv-timing: bad argument '%s'\n\n", a);
            usage(stderr);
            return 2;
        }
    }
    if (!report) {
        usage(stderr);
        return 2;
    }
    return cmd_report(report, argv[0], !no_cg);
}
