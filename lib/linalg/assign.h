/* Private: the linear assignment problem (lib/linalg/assign.c). */
#ifndef TRIKE_LINALG_ASSIGN_H
#define TRIKE_LINALG_ASSIGN_H

/* p[i] = the column assigned to row i, minimising sum_i cost[i n + p[i]] over the
 * permutations of n (cost row-major, n x n). Work: wd 4 (n + 1) doubles, wi 3 (n + 1) ints.
 * Allocates nothing. */
void trike_assign(const double *cost, int n, int *p, double *wd, int *wi);

#endif
