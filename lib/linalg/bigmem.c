/* Large buffers on huge pages (linalg/bigmem.h). */
#define _GNU_SOURCE
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include "linalg/bigmem.h"

#define BIG (8u << 20)   /* from here on, huge pages (below, the rounding up to 2 MiB pages costs more
                            memory than the faults it saves: a 600-state model took 70 B an entry) */
#define HUGE (2u << 20)  /* their size on x86-64 */

void *trike_big_alloc(size_t bytes)
{
    if (bytes < BIG)
        return malloc(bytes ? bytes : 1);
    void *p = NULL;
    if (posix_memalign(&p, HUGE, bytes) != 0)
        return NULL;
#ifdef MADV_HUGEPAGE
    (void)madvise(p, (bytes + HUGE - 1) / HUGE * HUGE, MADV_HUGEPAGE); /* advice only */
#endif
    return p;
}

void *trike_big_calloc(size_t bytes)
{
    if (bytes < BIG)
        return calloc(bytes ? bytes : 1, 1);
    void *p = trike_big_alloc(bytes);
    if (p)
        memset(p, 0, bytes);
    return p;
}
