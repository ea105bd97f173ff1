/* Timing helpers shared by the benchmarks: a monotonic clock and in-place sorting of repeat
 * times, from which each benchmark prints the median. */
#ifndef TRIKE_BENCH_H
#define TRIKE_BENCH_H
#include <stdlib.h>
#include <time.h>

static inline double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline int cmpd(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Sort t[0..n) ascending (for median, min and max). */
static inline void sort_times(double *t, int n)
{
    qsort(t, (size_t)n, sizeof *t, cmpd);
}
#endif
