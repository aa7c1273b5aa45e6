/* lrv_timing_machine.c - one line naming the machine a report was made on. */
#include "timing/lrv_timing.h"

#include <stdio.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

static void cpu_model(char *buf, size_t n)
{
    FILE *f = fopen("/proc/cpuinfo", "r");
    char line[256];
    snprintf(buf, n, "unknown CPU");
    if (!f)
        return;
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "model name", 10) == 0) {
            const char *p = strchr(line, ':');
            if (p) {
                p++;
                while (*p == ' ' || *p == '\t') p++;
                snprintf(buf, n, "%.*s", (int)strcspn(p, "\n"), p);
            }
            break;
        }
    }
    fclose(f);
}

void lrv_timing_machine(char *buf, size_t n)
{
    struct utsname u;
    char date[64], cpu[128];
    time_t now = time(NULL);
    struct tm tmv;
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    if (!buf || n == 0)
        return;
    if (uname(&u) != 0) {
        snprintf(u.machine, sizeof u.machine, "unknown");
        snprintf(u.sysname, sizeof u.sysname, "unknown");
        snprintf(u.release, sizeof u.release, "?");
    }
    if (gmtime_r(&now, &tmv) == NULL || strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S UTC", &tmv) == 0)
        snprintf(date, sizeof date, "unknown date");
    cpu_model(cpu, sizeof cpu);
    snprintf(buf, n, "%s, nproc %ld, %s (%s %s, %s)", u.machine, ncpu, date, u.sysname,
             u.release, cpu);
}
