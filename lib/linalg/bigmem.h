/* Private: large buffers backed by transparent huge pages where the kernel offers them (a
 * 2000-state model's text, its lifted entries and its matrices, 170 MB, took 42000 page faults:
 * a third of its read time). */
#ifndef TRIKE_LINALG_BIGMEM_H
#define TRIKE_LINALG_BIGMEM_H

#include <stddef.h>

/* bytes of memory to free() (NULL when there is none): from 8 MiB up aligned to 2 MiB and
 * advised as huge pages (madvise MADV_HUGEPAGE; a kernel that refuses leaves small ones). */
void *trike_big_alloc(size_t bytes);
/* the same, zeroed */
void *trike_big_calloc(size_t bytes);

#endif
