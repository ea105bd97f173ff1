/* Eigenvalues over speed tracked into branches, and critical speeds (trike/sweep.h;
 * theory.md section 10). */
#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include "trike/io.h"
#include "trike/modal.h"
#include "trike/sweep.h"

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

/* one thread's workspace */
typedef struct ctx {
    const trike_model *model;
    int n;
    trike_eval *ev;
    trike_modal_ws *ws;
    trike_modes modes;
} ctx;

static void ctx_free(ctx *c)
{
    trike_eval_free(c->ev);
    trike_modal_ws_free(c->ws);
    trike_modes_free(&c->modes);
}

static int ctx_init(ctx *c, const trike_model *md)
{
    memset(c, 0, sizeof *c);
    c->model = md;
    c->n = trike_model_nstates(md);
    int rc = trike_eval_alloc(md, &c->ev);
    if (rc == TRIKE_OK) rc = trike_modal_ws_alloc(&c->ws, c->n);
    if (rc == TRIKE_OK) rc = trike_modes_alloc(&c->modes, c->n, c->n);
    if (rc != TRIKE_OK)
        ctx_free(c);
    return rc;
}

/* the n eigenvalues at u (each member of a pair separately) with unit right eigenvectors */
static int point(ctx *c, double u, double complex *eig, double complex *vec, trike_diag *diag)
{
    const trike_ss *sys;
    int rc = trike_eval_at(c->ev, u, &sys, diag);
    if (rc == TRIKE_OK)
        rc = trike_modal(&sys->A, vec ? TRIKE_MODAL_NO_COND : TRIKE_MODAL_VALUES_ONLY, &c->modes, c->ws);
    if (rc != TRIKE_OK)
        return rc;
    const int n = c->n;
    int k = 0;
    for (int m = 0; m < c->modes.count && k < n; m++) {
        const trike_mode *md = &c->modes.mode[m];
        for (int member = 0; member < (md->oscillatory ? 2 : 1) && k < n; member++, k++) {
            eig[k] = member ? conj(md->eigenvalue) : md->eigenvalue;
            if (vec) {
                double nr = 0.0;
                for (int i = 0; i < n; i++)
                    nr = hypot(nr, cabs(md->shape[i]));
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

typedef struct job {
    ctx c;
    const double *u;
    int ns, first, stride;
    double complex *eig, *vec;
    int rc;
    trike_diag diag;
} job;

static void *run_job(void *arg)
{
    job *j = arg;
    const int n = j->c.n;
    for (int k = j->first; k < j->ns && j->rc == TRIKE_OK; k += j->stride)
        j->rc = point(&j->c, j->u[k], j->eig + (size_t)k * n, j->vec + (size_t)k * n * n, &j->diag);
    return NULL;
}

/* ---- assignment ---------------------------------------------------------------------------- */

/* Hungarian algorithm (Kuhn 1955, Munkres 1957; the O(n^3) potentials form): p[i] = column
 * assigned to row i minimising sum cost[i][p[i]]. work: 4 (n + 1) doubles + 3 (n + 1) ints. */
static void hungarian(const double *cost, int n, int *p, double *wd, int *wi)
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

/* ---- tracking with refinement ------------------------------------------------------------- */

typedef struct track {
    ctx *c;
    int n, max_refine;
    int npts, cap;
    double *u;
    double complex *eig, *vec;   /* branch-ordered */
    double *cost, *wd;
    int *perm, *wi;
    double complex *tmp_eig, *tmp_vec; /* scratch for midpoints: (max_refine + 1) levels */
    trike_diag *diag;
} track;

static int push(track *t, double u, const double complex *eig, const double complex *vec, const int *perm)
{
    const int n = t->n;
    if (t->npts == t->cap) {
        int cap = 2 * t->cap;
        double *u2 = realloc(t->u, (size_t)cap * sizeof *u2);
        if (!u2)
            return TRIKE_ENOMEM;
        t->u = u2;
        double complex *e2 = realloc(t->eig, (size_t)cap * n * sizeof *e2);
        if (!e2)
            return TRIKE_ENOMEM;
        t->eig = e2;
        double complex *v2 = realloc(t->vec, (size_t)cap * n * n * sizeof *v2);
        if (!v2)
            return TRIKE_ENOMEM;
        t->vec = v2;
        t->cap = cap;
    }
    t->u[t->npts] = u;
    for (int b = 0; b < n; b++) {
        int j = perm ? perm[b] : b;
        t->eig[(size_t)t->npts * n + b] = eig[j];
        memcpy(t->vec + ((size_t)t->npts * n + b) * n, vec + (size_t)j * n, (size_t)n * sizeof *vec);
    }
    t->npts++;
    return TRIKE_OK;
}

/* matches the last tracked point with the raw point (u, eig, vec), refining as needed */
static int match(track *t, double u, const double complex *eig, const double complex *vec, int depth)
{
    const int n = t->n, last = t->npts - 1;
    const double complex *pe = t->eig + (size_t)last * n, *pv = t->vec + (size_t)last * n * n;
    double scale = 0.0;
    for (int i = 0; i < n; i++)
        scale = fmax(scale, fmax(cabs(pe[i]), cabs(eig[i])));
    scale = fmax(scale, DBL_MIN);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double complex dot = 0.0;
            for (int q = 0; q < n; q++)
                dot += conj(pv[(size_t)i * n + q]) * vec[(size_t)j * n + q];
            double mac = creal(dot * conj(dot));
            t->cost[(size_t)i * n + j] = cabs(pe[i] - eig[j]) / scale + 0.05 * (1.0 - mac);
        }
    hungarian(t->cost, n, t->perm, t->wd, t->wi);
    int refine = 0;
    for (int i = 0; i < n && !refine; i++) {
        double c1 = t->cost[(size_t)i * n + t->perm[i]], c2 = INFINITY, gap = INFINITY;
        for (int j = 0; j < n; j++)
            if (j != t->perm[i])
                c2 = fmin(c2, t->cost[(size_t)i * n + j]);
        for (int j = 0; j < n; j++)
            if (j != i && pe[j] != conj(pe[i]))
                gap = fmin(gap, cabs(pe[i] - pe[j]));
        double move = cabs(pe[i] - eig[t->perm[i]]);
        if (c2 - c1 < 0.25 * c1 || move > 0.5 * gap)
            refine = 1;
    }
    double ulast = t->u[last];
    if (refine && depth < t->max_refine && (u - ulast) > 1e-9 * fmax(fabs(u), 1.0)) {
        double um = 0.5 * (ulast + u);
        double complex *me = t->tmp_eig + (size_t)depth * n, *mv = t->tmp_vec + (size_t)depth * n * n;
        int rc = point(t->c, um, me, mv, t->diag);
        if (rc == TRIKE_OK) rc = match(t, um, me, mv, depth + 1);
        if (rc == TRIKE_OK) rc = match(t, u, eig, vec, depth + 1);
        return rc;
    }
    return push(t, u, eig, vec, t->perm);
}

/* ---- critical speeds ----------------------------------------------------------------------- */

/* the eigenvalue at u nearest to the guess g */
static int nearest(ctx *c, double u, double complex g, double complex *out, double complex *buf)
{
    int rc = point(c, u, buf, NULL, NULL);
    if (rc != TRIKE_OK)
        return rc;
    int best = 0;
    for (int i = 1; i < c->n; i++)
        if (cabs(buf[i] - g) < cabs(buf[best] - g))
            best = i;
    *out = buf[best];
    return TRIKE_OK;
}

static int add_crit(trike_sweep *sw, int cap, int b, trike_critical_kind kind, double u, double complex lam)
{
    if (sw->ncrit == cap)
        return TRIKE_OK;
    trike_critical *c = &sw->crit[sw->ncrit++];
    c->branch = b;
    c->kind = kind;
    c->speed = u;
    c->eigenvalue = lam;
    snprintf(c->label, sizeof c->label, "%s", sw->label[b]);
    return TRIKE_OK;
}

static int criticals(ctx *c, trike_sweep *sw, double rtol, double complex *buf)
{
    const int n = sw->n, cap = 4 * n + 8;
    sw->crit = calloc((size_t)cap, sizeof *sw->crit);
    if (!sw->crit)
        return TRIKE_ENOMEM;
    for (int k = 0; k + 1 < sw->npts; k++) {
        for (int b = 0; b < n; b++) {
            double complex l0 = sw->eig[(size_t)k * n + b], l1 = sw->eig[(size_t)(k + 1) * n + b];
            double u0 = sw->speeds[k], u1 = sw->speeds[k + 1];
            int rc = TRIKE_OK;
            /* real part through zero (one member of a pair reports) */
            if (creal(l0) * creal(l1) < 0.0 && !(cimag(l0) < 0.0 && cimag(l1) < 0.0)) {
                double a = u0, fa = creal(l0), bb = u1, fb = creal(l1);
                double complex la = l0, lb = l1, lm = l0;
                int side = 0;
                double um = a;
                for (int it = 0; it < 200; it++) { /* Illinois (regula falsi, Dowell & Jarratt 1971) */
                    um = (a * fb - bb * fa) / (fb - fa);
                    double t = (um - u0) / (u1 - u0);
                    rc = nearest(c, um, la + (lb - la) * (um - a) / (bb - a + 1e-300), &lm, buf);
                    (void)t;
                    if (rc != TRIKE_OK)
                        return rc;
                    double fm = creal(lm);
                    if (fm == 0.0 || fabs(bb - a) <= rtol * fabs(um))
                        break;
                    if ((fm < 0.0) == (fa < 0.0)) {
                        a = um;
                        fa = fm;
                        la = lm;
                        if (side == -1)
                            fb *= 0.5;
                        side = -1;
                    } else {
                        bb = um;
                        fb = fm;
                        lb = lm;
                        if (side == 1)
                            fa *= 0.5;
                        side = 1;
                    }
                    if (fabs(bb - a) <= rtol * fabs(um))
                        break;
                }
                rc = add_crit(sw, cap, b, creal(l0) < 0.0 ? TRIKE_CRIT_DESTABILISING : TRIKE_CRIT_STABILISING,
                              um, lm);
            }
            /* real <-> complex: reported by the member with Im > 0 */
            int r0 = cimag(l0) == 0.0, r1 = cimag(l1) == 0.0;
            if (rc == TRIKE_OK && r0 != r1 && (r0 ? cimag(l1) > 0.0 : cimag(l0) > 0.0)) {
                double a = u0, bb = u1;
                double complex lr = r0 ? l0 : l1, lc = r0 ? l1 : l0, lm = lc;
                while (fabs(bb - a) > rtol * fmax(fabs(a), fabs(bb))) {
                    double um = 0.5 * (a + bb);
                    rc = nearest(c, um, 0.5 * (lr + lc), &lm, buf);
                    if (rc != TRIKE_OK)
                        return rc;
                    int real = cimag(lm) == 0.0;
                    if (real == r0)
                        a = um;
                    else
                        bb = um;
                }
                rc = add_crit(sw, cap, b, r0 ? TRIKE_CRIT_REAL_TO_COMPLEX : TRIKE_CRIT_COMPLEX_TO_REAL,
                              0.5 * (a + bb), lm);
            }
            if (rc != TRIKE_OK)
                return rc;
        }
    }
    return TRIKE_OK;
}

/* labels: each branch named as its mode at the tracked point nearest the nominal speed */
static int label_branches(ctx *c, const trike_model *model, trike_sweep *out, trike_diag *diag)
{
    const int n = out->n;
    double unom;
    int has = trike_model_speed(model, &unom);
    int kb = 0;
    for (int k = 0; k < out->npts; k++)
        if (has ? fabs(out->speeds[k] - unom) < fabs(out->speeds[kb] - unom) : k == out->npts / 2)
            kb = k;
    const trike_ss *sys;
    int rc = trike_eval_at(c->ev, out->speeds[kb], &sys, diag);
    if (rc == TRIKE_OK) rc = trike_modal(&sys->A, TRIKE_MODAL_FULL, &c->modes, c->ws);
    for (int b = 0; rc == TRIKE_OK && b < n; b++) {
        double complex lam = out->eig[(size_t)kb * n + b];
        double complex key = cimag(lam) < 0 ? conj(lam) : lam;
        int best = 0;
        for (int m = 1; m < c->modes.count; m++)
            if (cabs(c->modes.mode[m].eigenvalue - key) < cabs(c->modes.mode[best].eigenvalue - key))
                best = m;
        trike_model_mode_label(model, &c->modes.mode[best], out->label[b], sizeof out->label[b]);
    }
    for (int i = 0; i < out->ncrit; i++)
        snprintf(out->crit[i].label, sizeof out->crit[i].label, "%s", out->label[out->crit[i].branch]);
    return rc;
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
    memset(sw, 0, sizeof *sw);
}

int trike_sweep_run(const trike_model *model, const double *speeds, int ns,
                    const trike_sweep_opts *opts, trike_sweep *out, trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    trike_sweep_opts o = {1, 10, 1e-12};
    if (opts) {
        o = *opts;
        if (o.threads < 1)
            o.threads = 1;
        if (o.max_refine < 0 || o.max_refine > 30)
            o.max_refine = 10;
        if (!(o.rtol > 0.0))
            o.rtol = 1e-12;
    }
    if (ns < 1)
        return TRIKE_EINVAL;
    for (int k = 0; k < ns; k++)
        if (!isfinite(speeds[k]) || (k > 0 && !(speeds[k] > speeds[k - 1])))
            return TRIKE_EINVAL;
    const int n = trike_model_nstates(model);
    int T = o.threads > ns ? ns : o.threads;
    job *jobs = calloc((size_t)T, sizeof *jobs);
    double complex *geig = malloc((size_t)ns * n * sizeof *geig);
    double complex *gvec = malloc((size_t)ns * n * n * sizeof *gvec);
    int rc = jobs && geig && gvec ? TRIKE_OK : TRIKE_ENOMEM;
    int started = 0;
    for (int t = 0; rc == TRIKE_OK && t < T; t++) {
        rc = ctx_init(&jobs[t].c, model);
        if (rc == TRIKE_OK)
            started++;
        jobs[t].u = speeds;
        jobs[t].ns = ns;
        jobs[t].first = t;
        jobs[t].stride = T;
        jobs[t].eig = geig;
        jobs[t].vec = gvec;
        jobs[t].rc = TRIKE_OK;
    }
    if (rc == TRIKE_OK) {
        pthread_t th[64];
        int nth = T > 64 ? 64 : T, made = 0;
        for (int t = 1; t < nth; t++)
            if (pthread_create(&th[t], NULL, run_job, &jobs[t]) == 0)
                made = t;
            else
                break;
        run_job(&jobs[0]);
        for (int t = 1; t <= made; t++)
            pthread_join(th[t], NULL);
        for (int t = made + 1; t < T; t++) /* threads that could not start: run here */
            run_job(&jobs[t]);
        for (int t = 0; t < T && rc == TRIKE_OK; t++)
            if (jobs[t].rc != TRIKE_OK) {
                rc = jobs[t].rc;
                if (diag)
                    *diag = jobs[t].diag;
            }
    }
    /* tracking (serial, deterministic) */
    track tr = {0};
    if (rc == TRIKE_OK) {
        tr.c = &jobs[0].c;
        tr.n = n;
        tr.max_refine = o.max_refine;
        tr.cap = ns + 16;
        tr.u = malloc((size_t)tr.cap * sizeof *tr.u);
        tr.eig = malloc((size_t)tr.cap * n * sizeof *tr.eig);
        tr.vec = malloc((size_t)tr.cap * n * n * sizeof *tr.vec);
        tr.cost = malloc((size_t)n * n * sizeof *tr.cost);
        tr.wd = malloc(4 * ((size_t)n + 1) * sizeof *tr.wd);
        tr.perm = malloc((size_t)n * sizeof *tr.perm);
        tr.wi = malloc(3 * ((size_t)n + 1) * sizeof *tr.wi);
        tr.tmp_eig = malloc(((size_t)o.max_refine + 1) * n * sizeof *tr.tmp_eig);
        tr.tmp_vec = malloc(((size_t)o.max_refine + 1) * n * n * sizeof *tr.tmp_vec);
        tr.diag = diag;
        if (!tr.u || !tr.eig || !tr.vec || !tr.cost || !tr.wd || !tr.perm || !tr.wi || !tr.tmp_eig || !tr.tmp_vec)
            rc = TRIKE_ENOMEM;
        if (rc == TRIKE_OK) rc = push(&tr, speeds[0], geig, gvec, NULL);
        for (int k = 1; rc == TRIKE_OK && k < ns; k++)
            rc = match(&tr, speeds[k], geig + (size_t)k * n, gvec + (size_t)k * n * n, 0);
    }
    if (rc == TRIKE_OK) {
        out->n = n;
        out->npts = tr.npts;
        out->speeds = tr.u;
        out->eig = tr.eig;
        tr.u = NULL;
        tr.eig = NULL;
        out->label = calloc((size_t)n, sizeof *out->label);
        if (!out->label)
            rc = TRIKE_ENOMEM;
    }
    if (rc == TRIKE_OK)
        rc = label_branches(&jobs[0].c, model, out, diag);
    if (rc == TRIKE_OK) {
        double complex *buf = malloc((size_t)n * sizeof *buf);
        rc = buf ? criticals(&jobs[0].c, out, o.rtol, buf) : TRIKE_ENOMEM;
        free(buf);
        if (rc == TRIKE_OK)
            trike_sweep_sort_criticals(out);
    }
    free(tr.u);
    free(tr.eig);
    free(tr.vec);
    free(tr.cost);
    free(tr.wd);
    free(tr.perm);
    free(tr.wi);
    free(tr.tmp_eig);
    free(tr.tmp_vec);
    for (int t = 0; t < started; t++)
        ctx_free(&jobs[t].c);
    free(jobs);
    free(geig);
    free(gvec);
    if (rc != TRIKE_OK)
        trike_sweep_free(out);
    return rc;
}

/* ---- shards ------------------------------------------------------------------------------- */

void trike_sweep_shard_range(int ns, int k, int nshard, int *first, int *last)
{
    long a = (long)k * (ns - 1) / nshard, b = (long)(k + 1) * (ns - 1) / nshard;
    *first = (int)a;
    *last = (int)b;
}

int trike_sweep_merge(const trike_model *model, const trike_sweep *sh, int nshard, trike_sweep *out,
                      trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    if (nshard < 1)
        return TRIKE_EINVAL;
    const int n = sh[0].n;
    int total = 0, ncrit = 0;
    for (int s = 0; s < nshard; s++) {
        if (sh[s].n != n || sh[s].npts < 1)
            return TRIKE_EINVAL;
        total += sh[s].npts - (s > 0);
        ncrit += sh[s].ncrit;
        if (s > 0 && sh[s].speeds[0] != sh[s - 1].speeds[sh[s - 1].npts - 1])
            return TRIKE_EINVAL; /* shards must share their boundary speed */
    }
    out->n = n;
    out->speeds = malloc((size_t)total * sizeof *out->speeds);
    out->eig = malloc((size_t)total * n * sizeof *out->eig);
    out->label = calloc((size_t)n, sizeof *out->label);
    out->crit = calloc((size_t)ncrit + 1, sizeof *out->crit);
    int *perm = malloc((size_t)n * sizeof *perm), *used = calloc((size_t)n, sizeof *used);
    int rc = out->speeds && out->eig && out->label && out->crit && perm && used ? TRIKE_OK : TRIKE_ENOMEM;
    for (int b = 0; b < n; b++)
        perm[b] = b;
    int k = 0;
    for (int s = 0; rc == TRIKE_OK && s < nshard; s++) {
        const trike_sweep *w = &sh[s];
        if (s > 0) {
            /* perm[b]: the merged branch that shard branch b continues (equal eigenvalues) */
            const double complex *prev = out->eig + (size_t)(k - 1) * n;
            for (int b = 0; b < n; b++)
                used[b] = 0;
            for (int b = 0; b < n && rc == TRIKE_OK; b++) {
                int found = -1;
                for (int q = 0; q < n; q++)
                    if (!used[q] && prev[q] == w->eig[b]) {
                        found = q;
                        break;
                    }
                if (found < 0)
                    rc = TRIKE_EINVAL; /* not the same computation at the shared speed */
                else {
                    used[found] = 1;
                    perm[b] = found;
                }
            }
        }
        for (int p = s > 0; rc == TRIKE_OK && p < w->npts; p++, k++) {
            out->speeds[k] = w->speeds[p];
            for (int b = 0; b < n; b++)
                out->eig[(size_t)k * n + perm[b]] = w->eig[(size_t)p * n + b];
        }
        for (int i = 0; rc == TRIKE_OK && i < w->ncrit; i++) {
            out->crit[out->ncrit] = w->crit[i];
            out->crit[out->ncrit].branch = perm[w->crit[i].branch];
            out->ncrit++;
        }
    }
    free(perm);
    free(used);
    out->npts = k;
    ctx c;
    if (rc == TRIKE_OK && (rc = ctx_init(&c, model)) == TRIKE_OK) {
        rc = label_branches(&c, model, out, diag);
        ctx_free(&c);
    }
    if (rc == TRIKE_OK)
        trike_sweep_sort_criticals(out);
    else
        trike_sweep_free(out);
    return rc;
}
