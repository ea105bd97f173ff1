/* Dense column-major matrices (trike/mat.h). */
#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "linalg/bigmem.h"
#include "trike/mat.h"
#include "trike/status.h"

int trike_mat_alloc(trike_mat *m, int rows, int cols)
{
    m->rows = m->cols = 0;
    m->ld = 1;
    m->data = NULL;
    if (rows < 0 || cols < 0)
        return TRIKE_EINVAL;
    size_t count = (size_t)rows * (size_t)cols;
    if (count > 0) {
        m->data = count <= ((size_t)-1) / sizeof(double) ? trike_big_calloc(count * sizeof(double)) : NULL;
        if (!m->data)
            return TRIKE_ENOMEM;
    }
    m->rows = rows;
    m->cols = cols;
    m->ld = rows > 1 ? rows : 1;
    return TRIKE_OK;
}

void trike_mat_free(trike_mat *m)
{
    if (!m)
        return;
    free(m->data);
    m->data = NULL;
    m->rows = m->cols = 0;
    m->ld = 1;
}

trike_mat trike_mat_view(const trike_mat *m, int i0, int j0, int rows, int cols)
{
    assert(i0 >= 0 && j0 >= 0 && i0 + rows <= m->rows && j0 + cols <= m->cols);
    trike_mat v = {rows, cols, m->ld, NULL};
    if (m->data && rows > 0 && cols > 0)
        v.data = m->data + (size_t)i0 + (size_t)j0 * (size_t)m->ld;
    return v;
}

int trike_mat_copy(const trike_mat *src, trike_mat *dst)
{
    if (src->rows != dst->rows || src->cols != dst->cols)
        return TRIKE_EDIM;
    for (int j = 0; j < src->cols; j++)
        memcpy(&TRIKE_MAT_AT(*dst, 0, j), &TRIKE_MAT_AT(*src, 0, j),
               (size_t)src->rows * sizeof(double));
    return TRIKE_OK;
}

void trike_mat_set_zero(trike_mat *m)
{
    for (int j = 0; j < m->cols; j++)
        for (int i = 0; i < m->rows; i++)
            TRIKE_MAT_AT(*m, i, j) = 0.0;
}

void trike_mat_set_identity(trike_mat *m)
{
    trike_mat_set_zero(m);
    int k = m->rows < m->cols ? m->rows : m->cols;
    for (int i = 0; i < k; i++)
        TRIKE_MAT_AT(*m, i, i) = 1.0;
}

double trike_mat_max_abs(const trike_mat *m)
{
    double r = 0.0;
    for (int j = 0; j < m->cols; j++)
        for (int i = 0; i < m->rows; i++) {
            double a = fabs(TRIKE_MAT_AT(*m, i, j));
            if (isnan(a))
                return a;
            if (a > r)
                r = a;
        }
    return r;
}

int trike_mat_all_finite(const trike_mat *m)
{
    for (int j = 0; j < m->cols; j++)
        for (int i = 0; i < m->rows; i++)
            if (!isfinite(TRIKE_MAT_AT(*m, i, j)))
                return 0;
    return 1;
}
