/* Eigenvalues over speed tracked into branches, and critical speeds (trike/sweep.h;
 * theory.md section 10): the driver. The pieces are listed in model/sweep_impl.h. */
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "lti/tmpfile.h"
#include "model/sweep_impl.h"

const char *trike_critical_kind_name(trike_critical_kind kind)
{
    switch (kind) {
    case TRIKE_CRIT_DESTABILISING:
        return "destabilising";
    case TRIKE_CRIT_STABILISING:
        return "stabilising";
    case TRIKE_CRIT_REAL_TO_COMPLEX:
        return "real to complex";
    case TRIKE_CRIT_COMPLEX_TO_REAL:
        return "complex to real";
    }
    return "?";
}

const char *trike_critical_kind_text(trike_critical_kind kind)
{
    switch (kind) {
    case TRIKE_CRIT_DESTABILISING:
        return "becomes unstable";
    case TRIKE_CRIT_STABILISING:
        return "becomes stable";
    case TRIKE_CRIT_REAL_TO_COMPLEX:
        return "real pair turns oscillatory";
    case TRIKE_CRIT_COMPLEX_TO_REAL:
        return "oscillation turns into a real pair";
    }
    return "?";
}

void trike_sweep_ctx_free(ctx *c)
{
    trike_eval_free(c->ev);
    trike_modal_ws_free(c->ws);
    trike_modes_free(&c->modes);
}

int trike_sweep_ctx_init(ctx *c, const trike_model *md)
{
    memset(c, 0, sizeof *c);
    c->model = md;
    c->n = trike_model_nstates(md);
    int rc = trike_eval_alloc(md, &c->ev);
    if (rc == TRIKE_OK) rc = trike_modal_ws_alloc(&c->ws, c->n);
    if (rc == TRIKE_OK) rc = trike_modes_alloc(&c->modes, c->n, c->n);
    if (rc != TRIKE_OK)
        trike_sweep_ctx_free(c);
    return rc;
}

/* the n eigenvalues at u (each member of a pair separately) with unit right eigenvectors */
int trike_sweep_point(ctx *c, double u, double complex *eig, double complex *vec, trike_diag *diag)
{
    const trike_mat *A;
    int rc = trike_eval_state_matrix(c->ev, u, &A, diag);
    if (rc == TRIKE_OK)
        rc = trike_modal(A, vec ? TRIKE_MODAL_NO_COND : TRIKE_MODAL_VALUES_ONLY, &c->modes, c->ws);
    if (rc != TRIKE_OK)
        return rc;
    const int n = c->n;
    int k = 0;
    for (int m = 0; m < c->modes.count && k < n; m++) {
        const trike_mode *md = &c->modes.mode[m];
        for (int member = 0; member < (md->oscillatory ? 2 : 1) && k < n; member++, k++) {
            eig[k] = member ? conj(md->eigenvalue) : md->eigenvalue;
            if (vec) {
                const double nr = trike_sweep_vnorm(md->shape, n);
                for (int i = 0; i < n; i++) {
                    double complex x = nr > 0 ? md->shape[i] / nr : 0.0;
                    vec[(size_t)k * n + i] = member ? conj(x) : x;
                }
            }
        }
    }
    return TRIKE_OK;
}
/* ---- the grid, in parallel ---------------------------------------------------------------- */

static long pool_add(job *j)
{
    const size_t NN = (size_t)j->c.n * (size_t)j->c.n;
    if (j->npool == j->cap) {
        long cap = j->cap ? 2 * j->cap : 8;
        double complex *p = realloc(j->pool, (size_t)cap * NN * sizeof *p);
        if (!p)
            return -1;
        j->pool = p;
        j->cap = cap;
    }
    return j->npool++;
}

static int run_segment(job *j, int s0, int s1)
{
    const int n = j->c.n;
    const size_t NN = (size_t)n * (size_t)n;
    for (int k = s0; k <= s1; k++) {
        double complex *e = j->eig + (size_t)(k - j->c0) * n;
        int ok = 0, rc = TRIKE_OK;
        if (k > s0)
            rc = trike_sweep_cont_step(&j->k, &j->c, j->u[k], e, &ok, &j->diag);
        if (rc != TRIKE_OK)
            return rc;
        if (!ok) {
            if (k > s0 && j->ve[k - 1 - j->c0] < 0) { /* the previous chain ends at k - 1 */
                long off = pool_add(j);
                if (off < 0)
                    return TRIKE_ENOMEM;
                trike_sweep_cont_vectors(&j->k, j->k.hx[0], j->pool + (size_t)off * NN);
                j->ve[k - 1 - j->c0] = off;
            }
            long off = pool_add(j);
            if (off < 0)
                return TRIKE_ENOMEM;
            rc = trike_sweep_cont_start(&j->k, &j->c, j->u[k], e, j->pool + (size_t)off * NN, &j->diag);
            if (rc != TRIKE_OK)
                return rc;
            j->start[k - j->c0] = 1;
            j->vs[k - j->c0] = off;
            if (j->k.nh == 0) /* no inverse: the chain is this point alone */
                j->ve[k - j->c0] = off;
        }
    }
    if (j->ve[s1 - j->c0] < 0) {
        long off = pool_add(j);
        if (off < 0)
            return TRIKE_ENOMEM;
        trike_sweep_cont_vectors(&j->k, j->k.hx[0], j->pool + (size_t)off * NN);
        j->ve[s1 - j->c0] = off;
    }
    return TRIKE_OK;
}

static void *run_job(void *arg)
{
    job *j = arg;
    while (j->rc == TRIKE_OK) {
        int s = atomic_fetch_add(j->next, 1);
        if (s >= j->nseg)
            break;
        j->owner[s] = j->id;
        int s0 = j->c0 + s * SEG, s1 = s0 + SEG - 1;
        if (s1 > j->last)
            s1 = j->last;
        j->rc = run_segment(j, s0, s1);
    }
    return NULL;
}

/* ---- the driver ---------------------------------------------------------------------------- */

static int crit_order(const void *pa, const void *pb)
{
    const trike_critical *a = pa, *b = pb;
    if (a->speed != b->speed)
        return a->speed < b->speed ? -1 : 1;
    return (a->branch > b->branch) - (a->branch < b->branch);
}

void trike_sweep_sort_criticals(trike_sweep *sw)
{
    qsort(sw->crit, (size_t)sw->ncrit, sizeof *sw->crit, crit_order);
}

void trike_sweep_free(trike_sweep *sw)
{
    if (!sw)
        return;
    free(sw->speeds);
    free(sw->eig);
    free(sw->label);
    free(sw->crit);
    trike_sweep_store_close(sw->store);
    memset(sw, 0, sizeof *sw);
}

/* Segments per window: the grid is computed a window at a time (its segments in parallel),
   tracked, and let go, so that memory does not grow with the number of speeds. A window holds
   about 4 MB of eigenvalues, and from 2 to 16 segments per thread: the threads wait for each
   other at a window's end, for up to a segment each. */
static int window_segments(int n, int T, int nseg)
{
    long w = (4L << 20) / ((long)SEG * n * (long)sizeof(double complex));
    if (w > 16L * T)
        w = 16L * T;
    if (w < 2L * T)
        w = 2L * T;
    return w < nseg ? (int)w : nseg;
}

/* runs the window's segments [w0, w1) (of the grid from c0) on the T jobs */
static int run_window(job *jobs, int T, int wbase, int last, int nseg, trike_diag *diag)
{
    atomic_int next;
    atomic_init(&next, 0);
    for (int t = 0; t < T; t++) {
        jobs[t].c0 = wbase;
        jobs[t].last = last;
        jobs[t].nseg = nseg;
        jobs[t].next = &next;
        jobs[t].npool = 0;
        jobs[t].rc = TRIKE_OK;
    }
    pthread_t th[64];
    int made = 0;
    for (int t = 1; t < T; t++)
        if (pthread_create(&th[t], NULL, run_job, &jobs[t]) == 0)
            made = t;
        else
            break;
    run_job(&jobs[0]);
    for (int t = 1; t <= made; t++)
        pthread_join(th[t], NULL);
    for (int t = made + 1; t < T; t++) /* threads that could not start: run here */
        run_job(&jobs[t]);
    for (int t = 0; t < T; t++)
        if (jobs[t].rc != TRIKE_OK) {
            if (diag)
                *diag = jobs[t].diag;
            return jobs[t].rc;
        }
    return TRIKE_OK;
}

int trike_sweep_run_range(const trike_model *model, const double *speeds, int ns, int first,
                          int last, const trike_sweep_opts *opts, trike_sweep *out,
                          trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    trike_sweep_opts o = {1, 10, 1e-12, 0, NULL, NULL};
    if (opts) {
        o = *opts;
        if (o.threads < 1)
            o.threads = 1;
        if (o.max_refine < 0 || o.max_refine > 30)
            o.max_refine = 10;
        if (!(o.rtol > 0.0))
            o.rtol = 1e-12;
    }
    if (ns < 1 || first < 0 || last >= ns || first > last)
        return TRIKE_EINVAL;
    for (int k = 0; k < ns; k++)
        if (!isfinite(speeds[k]) || (k > 0 && !(speeds[k] > speeds[k - 1])))
            return TRIKE_EINVAL;
    const int n = trike_model_nstates(model);
    /* the segments that cover [first, last], from the segment boundary at or before first */
    const int c0 = first / SEG * SEG, np = last - c0 + 1, nseg = (np + SEG - 1) / SEG;
    int T = o.threads > nseg ? nseg : o.threads;
    if (T > 64)
        T = 64;
    const int wseg = window_segments(n, T, nseg), wpts = wseg * SEG;
    const size_t NN = (size_t)n * (size_t)n;
    job *jobs = calloc((size_t)T, sizeof *jobs);
    double complex *geig = malloc((size_t)wpts * n * sizeof *geig), *carry = malloc(NN * sizeof *carry);
    char *start = calloc((size_t)wpts, 1);
    long *vs = malloc((size_t)wpts * sizeof *vs), *ve = malloc((size_t)wpts * sizeof *ve);
    int *owner = malloc((size_t)wseg * sizeof *owner), *cur = malloc((size_t)n * sizeof *cur);
    int rc = jobs && geig && carry && start && vs && ve && owner && cur ? TRIKE_OK : TRIKE_ENOMEM;
    int started = 0;
    for (int t = 0; rc == TRIKE_OK && t < T; t++) {
        rc = trike_sweep_ctx_init(&jobs[t].c, model);
        if (rc == TRIKE_OK) {
            rc = trike_sweep_cont_init(&jobs[t].k, n);
            if (rc != TRIKE_OK)
                trike_sweep_ctx_free(&jobs[t].c);
        }
        if (rc == TRIKE_OK)
            started++;
        jobs[t].u = speeds;
        jobs[t].id = t;
        jobs[t].owner = owner;
        jobs[t].eig = geig;
        jobs[t].start = start;
        jobs[t].vs = vs;
        jobs[t].ve = ve;
    }
    /* tracking (serial, deterministic): within a chain the continuation keeps the order; chains
     * are joined by assignment */
    track tr;
    memset(&tr, 0, sizeof tr);
    if (rc == TRIKE_OK) {
        const long cap = last - first + 1 + (last - first + 1) / 64 + 64; /* room for refinement */
        rc = trike_sweep_track_init(&tr, &jobs[0].c, n, o.max_refine, o.rtol, cap, o.spool, diag);
    }
    for (int b = 0; rc == TRIKE_OK && b < n; b++)
        cur[b] = b;
    for (int wbase = c0; rc == TRIKE_OK && wbase <= last; wbase += wpts) {
        const int wlast = wbase + wpts - 1 < last ? wbase + wpts - 1 : last;
        memset(start, 0, (size_t)wpts);
        for (int k = 0; k < wpts; k++)
            vs[k] = ve[k] = -1;
        rc = run_window(jobs, T, wbase, last, (wlast - wbase) / SEG + 1, diag);
        for (int k = wbase > first ? wbase : first; rc == TRIKE_OK && k <= wlast; k++) {
            const int i = k - wbase;
            const double complex *e = geig + (size_t)i * n;
            if (k == first || !start[i]) {
                rc = trike_sweep_push(&tr, speeds[k], e, NULL, cur);
                continue;
            }
            /* a new chain: the previous one's end vectors, in branch order, then assignment */
            const double complex *pv = i == 0 ? carry : jobs[owner[(i - 1) / SEG]].pool + (size_t)ve[i - 1] * NN;
            for (int b = 0; b < n; b++)
                memcpy(tr.lastvec + (size_t)b * n, pv + (size_t)cur[b] * n, (size_t)n * sizeof *pv);
            rc = trike_sweep_match(&tr, speeds[k], e, jobs[owner[i / SEG]].pool + (size_t)vs[i] * NN, 0);
            if (rc == TRIKE_OK)
                memcpy(cur, tr.perm, (size_t)n * sizeof *cur);
        }
        if (rc == TRIKE_OK) /* the window's last chain end, for the next window's first point */
            memcpy(carry, jobs[owner[(wlast - wbase) / SEG]].pool + (size_t)ve[wlast - wbase] * NN, NN * sizeof *carry);
    }
    if (rc == TRIKE_OK) {
        out->n = n;
        out->npts = (int)tr.npts;
        out->speeds = tr.u;
        out->eig = tr.eig;
        out->store = tr.store;
        out->crit = tr.crit ? tr.crit : calloc(1, sizeof *out->crit);
        out->ncrit = tr.ncrit;
        tr.u = NULL;
        tr.eig = NULL;
        tr.store = NULL;
        tr.crit = NULL;
        out->label = calloc((size_t)n, sizeof *out->label);
        if (!out->label || !out->crit)
            rc = TRIKE_ENOMEM;
    }
    if (rc == TRIKE_OK)
        rc = trike_sweep_label_branches(&jobs[0].c, model, out, diag);
    if (rc == TRIKE_OK)
        trike_sweep_sort_criticals(out);
    if (rc == TRIKE_EIO && diag && !diag->message[0])
        snprintf(diag->message, sizeof diag->message, "cannot write the sweep's points to a temporary file in %s",
                 trike_tmpdir());
    trike_sweep_track_free(&tr);
    for (int t = 0; t < started; t++) {
        trike_sweep_ctx_free(&jobs[t].c);
        trike_sweep_cont_free(&jobs[t].k);
        free(jobs[t].pool);
    }
    free(jobs);
    free(geig);
    free(carry);
    free(start);
    free(vs);
    free(ve);
    free(owner);
    free(cur);
    if (rc != TRIKE_OK)
        trike_sweep_free(out);
    return rc;
}

int trike_sweep_run(const trike_model *model, const double *speeds, int ns,
                    const trike_sweep_opts *opts, trike_sweep *out, trike_diag *diag)
{
    if (ns < 1) {
        memset(out, 0, sizeof *out);
        return TRIKE_EINVAL;
    }
    return trike_sweep_run_range(model, speeds, ns, 0, ns - 1, opts, out, diag);
}

/* ---- a sweep's points, in memory or spooled ----------------------------------------------- */

int trike_sweep_points(const trike_sweep *sw, int k0, int count, double *u, double complex *eig)
{
    if (k0 < 0 || count < 0 || k0 > sw->npts - count)
        return TRIKE_EINVAL;
    if (sw->store)
        return trike_sweep_store_points(sw->store, k0, count, u, eig);
    if (u)
        memcpy(u, sw->speeds + k0, (size_t)count * sizeof *u);
    if (eig)
        memcpy(eig, sw->eig + (size_t)k0 * sw->n, (size_t)count * sw->n * sizeof *eig);
    return TRIKE_OK;
}

int trike_sweep_branch(const trike_sweep *sw, int b, int k0, int count, double complex *eig)
{
    if (b < 0 || b >= sw->n || k0 < 0 || count < 0 || k0 > sw->npts - count)
        return TRIKE_EINVAL;
    if (sw->store)
        return trike_sweep_store_branch(sw->store, b, k0, count, eig);
    for (int k = 0; k < count; k++)
        eig[k] = sw->eig[(size_t)(k0 + k) * sw->n + b];
    return TRIKE_OK;
}

