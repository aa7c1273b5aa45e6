/* flight_include_probe.c - not a test binary: run_tests.sh compiles it
 * twice.  With the flight-only include path (kernels/, src/, weights/) the
 * #include below must fail, because flight code may not reach into
 * platform/; with the full path of host code it must compile, which shows
 * the failure is the include path's and not a missing file. */
#include "log/lrv_log.h"

int flight_include_probe(void);

int flight_include_probe(void)
{
    return (int)sizeof(lrv_log_header_t);
}
