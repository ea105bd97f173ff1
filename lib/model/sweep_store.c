/* A sweep's tracked points on disk, in blocks stored column by column (model/sweep_store.h). */
#include "model/sweep_store.h"
#include "lti/tmpfile.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "trike/status.h"

/* Points per block: a block's eigenvalues take about 1 MB (P = 2048 for 21 branches), and a
   block holds at least 64 points and at most 4096. */
static int block_points(int n)
{
    int P = 4096;
    while (P > 64 && (size_t)P * (size_t)n * sizeof(double complex) > ((size_t)1 << 20))
        P /= 2;
    return P;
}

int trike_sweep_store_open(trike_sweep_store **out, int n)
{
    *out = NULL;
    if (n < 1)
        return TRIKE_EINVAL;
    trike_sweep_store *st = calloc(1, sizeof *st);
    if (!st)
        return TRIKE_ENOMEM;
    st->n = n;
    st->P = block_points(n);
    st->fd = -1;
    st->ncols = 0;
    st->pu = malloc((size_t)st->P * sizeof *st->pu);
    st->pe = malloc((size_t)st->P * (size_t)n * sizeof *st->pe);
    st->col = malloc((size_t)st->P * sizeof *st->col);
    if (!st->pu || !st->pe || !st->col) {
        trike_sweep_store_close(st);
        return TRIKE_ENOMEM;
    }
    *out = st;
    return TRIKE_OK;
}

void trike_sweep_store_close(trike_sweep_store *st)
{
    if (!st)
        return;
    if (st->fd >= 0)
        close(st->fd);
    free(st->off);
    free(st->pu);
    free(st->pe);
    free(st->col);
    free(st);
}

/* the index with room for ncols columns of at least blocks blocks (column-major) */
static int index_room(trike_sweep_store *st, int ncols, long blocks)
{
    if (ncols <= st->ncols && blocks <= st->blkcap)
        return TRIKE_OK;
    long cap = st->blkcap;
    while (cap < blocks)
        cap = cap ? 2 * cap : 16;
    const int nc = ncols > st->ncols ? ncols : st->ncols;
    off_t *o = calloc((size_t)nc * (size_t)cap, sizeof *o);
    if (!o)
        return TRIKE_ENOMEM;
    for (int c = 0; c < st->ncols; c++)
        memcpy(o + (size_t)c * cap, st->off + (size_t)c * st->blkcap, (size_t)st->blkcap * sizeof *o);
    free(st->off);
    st->off = o;
    st->blkcap = cap;
    st->ncols = nc;
    return TRIKE_OK;
}

static int fail(trike_sweep_store *st, int rc)
{
    if (st->err == TRIKE_OK)
        st->err = rc;
    return st->err;
}

/* appends len bytes to the file (created on first use), its offset in *at */
static int append(trike_sweep_store *st, const void *p, size_t len, off_t *at)
{
    if (st->fd < 0 && (st->fd = trike_tmpfile_fd()) < 0)
        return fail(st, TRIKE_EIO);
    *at = st->end;
    const char *q = p;
    while (len > 0) {
        ssize_t w = pwrite(st->fd, q, len, st->end);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return fail(st, TRIKE_EIO);
        q += w;
        len -= (size_t)w;
        st->end += w;
    }
    return TRIKE_OK;
}

static int read_at(const trike_sweep_store *st, void *p, size_t len, off_t at)
{
    char *q = p;
    while (len > 0) {
        ssize_t r = pread(st->fd, q, len, at);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            return TRIKE_EIO;
        q += r;
        len -= (size_t)r;
        at += r;
    }
    return TRIKE_OK;
}

/* point mode: the pending block to disk, column by column */
static int flush_block(trike_sweep_store *st)
{
    const long j = st->nflushed / st->P, cnt = st->npts - st->nflushed;
    int rc = index_room(st, st->n + 1, j + 1);
    if (rc != TRIKE_OK)
        return fail(st, rc);
    if ((rc = append(st, st->pu, (size_t)cnt * sizeof *st->pu, &st->off[j])) != TRIKE_OK)
        return rc;
    for (int b = 0; b < st->n; b++) {
        for (long k = 0; k < cnt; k++)
            st->col[k] = st->pe[(size_t)k * st->n + b];
        rc = append(st, st->col, (size_t)cnt * sizeof *st->col, &st->off[(size_t)(1 + b) * st->blkcap + j]);
        if (rc != TRIKE_OK)
            return rc;
    }
    st->nflushed = st->npts;
    return TRIKE_OK;
}

int trike_sweep_store_push(trike_sweep_store *st, double u, const double complex *eig)
{
    if (st->err != TRIKE_OK)
        return st->err;
    if (st->npts - st->nflushed == st->P) {
        int rc = flush_block(st);
        if (rc != TRIKE_OK)
            return rc;
    }
    const long i = st->npts - st->nflushed;
    st->pu[i] = u;
    memcpy(st->pe + (size_t)i * st->n, eig, (size_t)st->n * sizeof *eig);
    st->npts++;
    return TRIKE_OK;
}

/* ---- column mode -------------------------------------------------------------------------- */

static int column_chunk(trike_sweep_store *st)
{
    const int c = st->ncols - 1;
    const long j = (st->clen - st->cfill) / st->P;
    int rc = index_room(st, st->ncols, j + 1);
    if (rc != TRIKE_OK)
        return fail(st, rc);
    const size_t size = c == 0 ? sizeof(double) : sizeof(double complex);
    if (c == 0) /* the speeds are packed as doubles in the scratch */
        rc = append(st, st->col, (size_t)st->cfill * size, &st->off[j]);
    else
        rc = append(st, st->col, (size_t)st->cfill * size, &st->off[(size_t)c * st->blkcap + j]);
    st->cfill = 0;
    return rc;
}

int trike_sweep_store_column_begin(trike_sweep_store *st, int c)
{
    if (st->err != TRIKE_OK)
        return st->err;
    if (c != st->ncols || (!st->colmode && st->npts) || (c == 0 && st->npts))
        return TRIKE_EINVAL;
    st->colmode = 1;
    int rc = index_room(st, c + 1, st->blkcap ? st->blkcap : 1);
    if (rc != TRIKE_OK)
        return fail(st, rc);
    st->ncols = c + 1;
    if (c > st->n)
        st->n = c;
    st->cfill = st->clen = 0;
    return TRIKE_OK;
}

/* count values of size bytes each (a double or a double complex) onto the column */
static int column_add(trike_sweep_store *st, const void *v, size_t size, long count)
{
    if (st->err != TRIKE_OK)
        return st->err;
    const char *src = v;
    char *dst = (char *)(void *)st->col;
    for (long i = 0; i < count; i++) {
        memcpy(dst + (size_t)st->cfill++ * size, src + (size_t)i * size, size);
        st->clen++;
        if (st->cfill == st->P) {
            int rc = column_chunk(st);
            if (rc != TRIKE_OK)
                return rc;
        }
    }
    return TRIKE_OK;
}

int trike_sweep_store_column_add(trike_sweep_store *st, const double complex *v, long count)
{
    return column_add(st, v, sizeof *v, count);
}

int trike_sweep_store_column_add_real(trike_sweep_store *st, const double *v, long count)
{
    return column_add(st, v, sizeof *v, count); /* the speeds, packed as doubles */
}

int trike_sweep_store_column_end(trike_sweep_store *st)
{
    if (st->err != TRIKE_OK)
        return st->err;
    if (st->cfill > 0) {
        int rc = column_chunk(st);
        if (rc != TRIKE_OK)
            return rc;
    }
    if (st->ncols == 1)
        st->npts = st->clen;
    else if (st->clen != st->npts)
        return fail(st, TRIKE_EINVAL);
    return TRIKE_OK;
}

/* ---- reading ------------------------------------------------------------------------------ */

/* on disk: every point in column mode, those before nflushed in point mode */
static long on_disk(const trike_sweep_store *st)
{
    return st->colmode ? st->npts : st->nflushed;
}

/* the points from k on that one read takes: to the end of k's block, of the request (end) and
   of what is on disk */
static long piece(const trike_sweep_store *st, long k, long end, long disk)
{
    long m = (k / st->P + 1) * st->P - k;
    if (m > end - k)
        m = end - k;
    if (m > disk - k)
        m = disk - k;
    return m;
}

int trike_sweep_store_points(const trike_sweep_store *st, long k0, long count, double *u, double complex *eig)
{
    if (k0 < 0 || count < 0 || k0 + count > st->npts)
        return TRIKE_EINVAL;
    const long disk = on_disk(st);
    enum { CH = 256 };
    double complex tmp[CH];
    for (long k = k0; k < k0 + count;) {
        if (k >= disk) { /* the pending block, in memory */
            const long i = k - disk, m = k0 + count - k;
            if (u)
                memcpy(u + (k - k0), st->pu + i, (size_t)m * sizeof *u);
            if (eig)
                memcpy(eig + (size_t)(k - k0) * st->n, st->pe + (size_t)i * st->n, (size_t)m * st->n * sizeof *eig);
            break;
        }
        const long j = k / st->P, a = k - j * st->P;
        long m = piece(st, k, k0 + count, disk);
        if (m > CH)
            m = CH;
        int rc = TRIKE_OK;
        if (u)
            rc = read_at(st, u + (k - k0), (size_t)m * sizeof *u, st->off[j] + a * (off_t)sizeof *u);
        for (int b = 0; eig && rc == TRIKE_OK && b < st->n; b++) {
            rc = read_at(st, tmp, (size_t)m * sizeof *tmp,
                         st->off[(size_t)(1 + b) * st->blkcap + j] + a * (off_t)sizeof *tmp);
            for (long i = 0; i < m; i++)
                eig[(size_t)(k - k0 + i) * st->n + b] = tmp[i];
        }
        if (rc != TRIKE_OK)
            return rc;
        k += m;
    }
    return TRIKE_OK;
}

int trike_sweep_store_branch(const trike_sweep_store *st, int b, long k0, long count, double complex *eig)
{
    if (b < 0 || b >= st->n || k0 < 0 || count < 0 || k0 + count > st->npts)
        return TRIKE_EINVAL;
    const long disk = on_disk(st);
    for (long k = k0; k < k0 + count;) {
        if (k >= disk) {
            for (long i = k; i < k0 + count; i++)
                eig[i - k0] = st->pe[(size_t)(i - disk) * st->n + b];
            break;
        }
        const long j = k / st->P, a = k - j * st->P;
        const long m = piece(st, k, k0 + count, disk);
        int rc = read_at(st, eig + (k - k0), (size_t)m * sizeof *eig,
                         st->off[(size_t)(1 + b) * st->blkcap + j] + a * (off_t)sizeof *eig);
        if (rc != TRIKE_OK)
            return rc;
        k += m;
    }
    return TRIKE_OK;
}
