/* lrv_lsan_suppressions.c - LeakSanitizer's built-in suppressions for the
 * test binaries: OSMesa keeps a few hundred bytes per context for the life
 * of the process by design.  Only leaks whose stack passes through
 * libOSMesa.so are ignored; lrv's own leaks still fail the asan suite.  The
 * hook is only called by the sanitizer runtime. */
const char *__lsan_default_suppressions(void);

const char *__lsan_default_suppressions(void)
{
    return "leak:libOSMesa.so\n";
}
