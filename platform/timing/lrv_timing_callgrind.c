/* lrv_timing_callgrind.c - callgrind runner and output parser; see
 * lrv_timing_callgrind.h. */
#include "timing/lrv_timing_callgrind.h"
#include "timing/lrv_timing.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

/* Allocator functions as callgrind names them (glibc aliases included).
 * Not free itself: libraries call free(NULL) on hot paths (zstd does, in
 * ZSTD_decompressDCtx), which is a test and a return; freeing a real block
 * goes through _int_free. */
static const char *const alloc_fns[] = {
    "malloc", "calloc", "realloc", "reallocarray", "posix_memalign", "aligned_alloc",
    "memalign", "valloc", "__libc_malloc", "__libc_calloc", "__libc_realloc",
    "_int_malloc", "_int_realloc", "_int_free", "mmap", "mmap64", "brk", "sbrk",
};

int lrv_callgrind_find(char *buf, size_t n)
{
    const char *path = getenv("PATH");
    const char *p;
    if (!buf || n == 0)
        return 0;
    buf[0] = '\0';
    if (!path || !*path)
        path = "/usr/bin:/bin";
    for (p = path; *p;) {
        const char *end = strchr(p, ':');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        int w = snprintf(buf, n, "%.*s%svalgrind", (int)len, p, len ? "/" : "./");
        if (w > 0 && (size_t)w < n && access(buf, X_OK) == 0)
            return 1;
        if (!end)
            break;
        p = end + 1;
    }
    buf[0] = '\0';
    return 0;
}

void lrv_callgrind_self_exe(const char *argv0, char *buf, size_t n)
{
    ssize_t got;
    if (!buf || n == 0)
        return;
    got = readlink("/proc/self/exe", buf, n - 1);
    if (got > 0) {
        buf[got] = '\0';
        return;
    }
    snprintf(buf, n, "%s", argv0 ? argv0 : "lrv-timing");
}

static int is_alloc_fn(const char *name, size_t len)
{
    size_t i;
    for (i = 0; i < sizeof alloc_fns / sizeof alloc_fns[0]; i++)
        if (strlen(alloc_fns[i]) == len && memcmp(alloc_fns[i], name, len) == 0)
            return 1;
    return 0;
}

/* The first unsigned number after the keyword's colon. */
static int parse_count(const char *line, uint64_t *v)
{
    const char *p = strchr(line, ':');
    char *end;
    unsigned long long x;
    if (!p)
        return 0;
    x = strtoull(p + 1, &end, 10);
    if (end == p + 1)
        return 0;
    *v = (uint64_t)x;
    return 1;
}

lrv_status_t lrv_callgrind_parse(const char *path, lrv_callgrind_result_t *out)
{
    FILE *f;
    char *line = NULL;
    size_t cap = 0;
    int have_totals = 0, have_summary = 0;
    uint64_t totals = 0, summary = 0;
    if (!path || !out)
        return LRV_ERR_ARG;
    f = fopen(path, "r");
    if (!f) {
        snprintf(out->why, sizeof out->why, "cannot read callgrind output %.100s", path);
        return LRV_ERR_IO;
    }
    while (getline(&line, &cap, f) > 0) {
        if (strncmp(line, "totals:", 7) == 0)
            have_totals = parse_count(line, &totals);
        else if (strncmp(line, "summary:", 8) == 0)
            have_summary = parse_count(line, &summary);
        else if (!out->allocates && (strncmp(line, "fn=", 3) == 0 || strncmp(line, "cfn=", 4) == 0)) {
            /* "fn=name", or "fn=(id) name" if strings are compressed; a
             * recursion depth suffix is "name'2". */
            const char *name = strchr(line, '=') + 1;
            size_t len;
            if (*name == '(') {
                const char *sp = strchr(name, ' ');
                name = sp ? sp + 1 : name + strlen(name);
            }
            len = strcspn(name, "'\n");
            if (is_alloc_fn(name, len)) {
                out->allocates = 1;
                snprintf(out->alloc_fn, sizeof out->alloc_fn, "%.*s", (int)len, name);
            }
        }
    }
    free(line);
    fclose(f);
    if (!have_totals && !have_summary) {
        snprintf(out->why, sizeof out->why, "no totals: or summary: line in the callgrind output");
        return LRV_ERR_FORMAT;
    }
    out->ir = have_totals ? totals : summary;
    return LRV_OK;
}

lrv_status_t lrv_callgrind_count(const char *valgrind, const char *self_exe, const char *name,
                                 lrv_callgrind_result_t *out)
{
    const char *tmpdir = getenv("TMPDIR");
    char tmp[512], outopt[600];
    char *argv[10];
    int fd, status;
    pid_t pid;
    lrv_status_t st;
    if (!valgrind || !self_exe || !name || !out)
        return LRV_ERR_ARG;
    memset(out, 0, sizeof *out);
    snprintf(tmp, sizeof tmp, "%s/lrv-timing-cg-XXXXXX", tmpdir && *tmpdir ? tmpdir : "/tmp");
    fd = mkstemp(tmp);
    if (fd < 0) {
        snprintf(out->why, sizeof out->why, "cannot create a temporary file in %.100s",
                 tmpdir && *tmpdir ? tmpdir : "/tmp");
        return LRV_ERR_IO;
    }
    close(fd);
    snprintf(outopt, sizeof outopt, "--callgrind-out-file=%s", tmp);
    argv[0] = (char *)valgrind;
    argv[1] = (char *)"--tool=callgrind";
    argv[2] = (char *)"--collect-atstart=no";
    argv[3] = (char *)"--toggle-collect=" LRV_TIMING_STEP_SYMBOL;
    argv[4] = (char *)"--compress-strings=no";
    argv[5] = outopt;
    argv[6] = (char *)self_exe;
    argv[7] = (char *)"--once";
    argv[8] = (char *)name;
    argv[9] = NULL;
    fflush(NULL);
    pid = fork();
    if (pid < 0) {
        unlink(tmp);
        snprintf(out->why, sizeof out->why, "fork failed");
        return LRV_ERR_IO;
    }
    if (pid == 0) {
        int nul = open("/dev/null", O_WRONLY);
        if (nul >= 0) {
            dup2(nul, 1);
            dup2(nul, 2);
        }
        setenv("LD_BIND_NOW", "1", 1);
        execv(valgrind, argv);
        _exit(127);
    }
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            unlink(tmp);
            snprintf(out->why, sizeof out->why, "waitpid failed");
            return LRV_ERR_IO;
        }
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        unlink(tmp);
        snprintf(out->why, sizeof out->why, "`valgrind --tool=callgrind %s --once %s` %s %d",
                 self_exe, name, WIFEXITED(status) ? "exited with" : "killed by signal",
                 WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status));
        return LRV_ERR_IO;
    }
    st = lrv_callgrind_parse(tmp, out);
    unlink(tmp);
    return st;
}
