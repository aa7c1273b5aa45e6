/* heap_symbol_probe.c - an object that references the allocator on purpose.
 * run_tests.sh checks that its heap-symbol scan flags this object, so the scan
 * of the flight objects is known to be able to fail. */
#include <stdlib.h>

void *heap_symbol_probe(size_t n);

void *heap_symbol_probe(size_t n)
{
    return malloc(n);
}
