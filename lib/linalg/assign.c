/* The linear assignment problem by the Hungarian algorithm (Kuhn 1955, Munkres 1957; the
 * O(n^3) potentials form). Used to track eigenvalues from one speed or parameter value to
 * the next (sweeps, mode labels). */
#include <math.h>
#include <stddef.h>
#include "linalg/assign.h"

void trike_assign(const double *cost, int n, int *p, double *wd, int *wi)
{
    double *uu = wd, *vv = wd + (n + 1), *minv = wd + 2 * (n + 1);
    int *pp = wi, *way = wi + (n + 1), *used = wi + 2 * (n + 1);
    for (int i = 0; i <= n; i++) {
        uu[i] = vv[i] = 0.0;
        pp[i] = way[i] = 0;
    }
    for (int i = 1; i <= n; i++) {
        pp[0] = i;
        int j0 = 0;
        for (int j = 0; j <= n; j++) {
            minv[j] = INFINITY;
            used[j] = 0;
        }
        do {
            used[j0] = 1;
            int i0 = pp[j0], j1 = 0;
            double delta = INFINITY;
            for (int j = 1; j <= n; j++)
                if (!used[j]) {
                    double cur = cost[(size_t)(i0 - 1) * n + (j - 1)] - uu[i0] - vv[j];
                    if (cur < minv[j]) {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if (minv[j] < delta) {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            for (int j = 0; j <= n; j++)
                if (used[j]) {
                    uu[pp[j]] += delta;
                    vv[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            j0 = j1;
        } while (pp[j0] != 0);
        do {
            int j1 = way[j0];
            pp[j0] = pp[j1];
            j0 = j1;
        } while (j0);
    }
    for (int j = 1; j <= n; j++)
        p[pp[j] - 1] = j - 1;
}
