/* Stability boundaries of one parameter (trike/design.h: trike_boundary_run; theory.md 13).
 *
 * Curves of Re lambda(p, u) = 0 in the window [lo, hi] x [umin, umax], each for one eigenvalue
 * followed by continuation (lib/study/trace.c). Seeds: the critical speeds of sweeps at nseeds
 * values of p (trike/sweep.h, which finds them to 1e-12), and the points where an eigenvalue
 * crosses the window's speed ends between those values (the count of unstable modes at
 * u = umin and u = umax changes; bisection on the count, then Newton). A seed already on a
 * traced curve is skipped: each curve passes exactly through the grid's values of p (the
 * points added there), where its seeds are. After tracing, curves of different eigenvalues that
 * cross are found by segment intersection and the crossing solved by Newton on both real parts.
 * Closed curves that no grid value of p meets are not found (theory.md 13.3).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "study/trace.h"
#include "trike/sweep.h"
#include "trike/vehicle.h"

const char *trike_boundary_end_name(trike_boundary_end e)
{
    switch (e) {
    case TRIKE_BEND_EDGE:
        return "edge";
    case TRIKE_BEND_CLOSED:
        return "closed";
    case TRIKE_BEND_REAL:
        return "meeting";
    case TRIKE_BEND_STALLED:
        break;
    }
    return "stalled";
}

void trike_boundary_free(trike_boundary *b)
{
    if (!b)
        return;
    for (int c = 0; b->curve && c < b->ncurves; c++)
        free(b->curve[c].pt);
    free(b->curve);
    free(b->fold);
    free(b->cross);
    memset(b, 0, sizeof *b);
}

/* H = Re lambda of the eigenvalue nearest p->lam, with its gradient in the scaled plane */
static int eig_eval(tracer *tr, double X, double Y, trace_pt *p)
{
    const double par = tr->lo[0] + X * tr->span[0], u = tr->lo[1] + Y * tr->span[1];
    int rc = study_point_modes(&tr->sp, &par, u, tr->diag);
    if (rc != TRIKE_OK)
        return rc;
    const int i = study_point_nearest(&tr->sp, p->lam, &p->gap);
    double complex dldu, dldp;
    rc = study_point_derivs(&tr->sp, i, &dldu, &dldp, tr->diag);
    if (rc != TRIKE_OK)
        return rc;
    p->X = X;
    p->Y = Y;
    p->lam = tr->sp.md.mode[i].eigenvalue;
    p->osc = tr->sp.md.mode[i].oscillatory;
    p->H = creal(p->lam);
    p->scale = 0.0;
    for (int m = 0; m < tr->sp.md.count; m++)
        p->scale = fmax(p->scale, cabs(tr->sp.md.mode[m].eigenvalue));
    p->dlX = dldp * tr->span[0];
    p->dlY = dldu * tr->span[1];
    p->gX = creal(p->dlX);
    p->gY = creal(p->dlY);
    return TRIKE_OK;
}

typedef struct seed {
    double X, Y;
    double complex lam;
    char label[48];
    int used;
} seed;

typedef struct {
    seed *s;
    int n, cap;
} seeds;

static int add_seed(seeds *ss, double X, double Y, double complex lam, const char *label)
{
    if (ss->n == ss->cap) {
        const int cap = ss->cap ? 2 * ss->cap : 32;
        seed *ns = realloc(ss->s, (size_t)cap * sizeof *ns);
        if (!ns)
            return TRIKE_ENOMEM;
        ss->s = ns;
        ss->cap = cap;
    }
    seed *s = &ss->s[ss->n++];
    s->X = X;
    s->Y = Y;
    s->lam = cimag(lam) < 0 ? conj(lam) : lam;
    snprintf(s->label, sizeof s->label, "%s", label);
    s->used = 0;
    return TRIKE_OK;
}

/* the critical speeds of a sweep at each grid value of p */
static int sweep_seeds(tracer *tr, const double *us, int ns, seeds *ss, long *neig)
{
    for (int j = 0; j < tr->nseeds; j++) {
        const double X = (double)j / (tr->nseeds - 1), par = tr->lo[0] + X * tr->span[0];
        int rc = study_point_modes(&tr->sp, &par, us[0], tr->diag); /* the model at p */
        trike_sweep sw = {0};
        trike_sweep_opts so = {1, 10, 1e-12, 0, NULL, NULL};
        if (rc == TRIKE_OK) rc = trike_sweep_run(tr->sp.cur, us, ns, &so, &sw, tr->diag);
        if (rc == TRIKE_OK) *neig += sw.npts;
        for (int c = 0; rc == TRIKE_OK && c < sw.ncrit; c++) {
            const trike_critical *cr = &sw.crit[c];
            if (cr->kind == TRIKE_CRIT_DESTABILISING || cr->kind == TRIKE_CRIT_STABILISING)
                rc = add_seed(ss, X, (cr->speed - tr->lo[1]) / tr->span[1], cr->eigenvalue, cr->label);
        }
        trike_sweep_free(&sw);
        if (rc != TRIKE_OK)
            return rc;
    }
    return TRIKE_OK;
}

/* unstable modes at (X, Y) */
static int unstable_count(tracer *tr, double X, double Y, int *count)
{
    const double par = tr->lo[0] + X * tr->span[0], u = tr->lo[1] + Y * tr->span[1];
    int rc = study_point_modes(&tr->sp, &par, u, tr->diag);
    *count = 0;
    for (int i = 0; rc == TRIKE_OK && i < tr->sp.md.count; i++)
        *count += creal(tr->sp.md.mode[i].eigenvalue) > tr->sp.md.mode[i].rounding_level;
    return rc;
}

/* the label of the mode nearest lam at (X, Y) */
static int label_at(tracer *tr, double X, double Y, double complex lam, char *label)
{
    const double par = tr->lo[0] + X * tr->span[0], u = tr->lo[1] + Y * tr->span[1];
    int rc = study_point_modes(&tr->sp, &par, u, tr->diag);
    trike_label *lab = rc == TRIKE_OK ? malloc((size_t)tr->sp.md.count * sizeof *lab) : NULL;
    if (rc == TRIKE_OK && !lab)
        rc = TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_model_label_modes(tr->sp.cur, u, &tr->sp.md, lab);
    if (rc == TRIKE_OK)
        snprintf(label, 48, "%s", lab[study_point_nearest(&tr->sp, lam, NULL)]);
    free(lab);
    return rc;
}

/* eigenvalues crossing the window's speed ends between grid values of p */
static int edge_seeds(tracer *tr, seeds *ss)
{
    for (int side = 0; side < 2; side++) {
        const double Y = side;
        int prev = 0, rc = unstable_count(tr, 0.0, Y, &prev);
        for (int j = 1; rc == TRIKE_OK && j < tr->nseeds; j++) {
            double a = (double)(j - 1) / (tr->nseeds - 1), b = (double)j / (tr->nseeds - 1);
            int cb, ca = prev;
            if ((rc = unstable_count(tr, b, Y, &cb)) != TRIKE_OK)
                return rc;
            prev = cb;
            if (ca == cb)
                continue;
            for (int it = 0; it < 50 && rc == TRIKE_OK; it++) {
                const double m = 0.5 * (a + b);
                int cm;
                if ((rc = unstable_count(tr, m, Y, &cm)) == TRIKE_OK) {
                    if (cm == ca) a = m; else b = m;
                }
            }
            /* the eigenvalue nearest the imaginary axis there, solved on the side */
            int best = 0;
            for (int i = 1; rc == TRIKE_OK && i < tr->sp.md.count; i++)
                if (fabs(creal(tr->sp.md.mode[i].eigenvalue)) < fabs(creal(tr->sp.md.mode[best].eigenvalue)))
                    best = i;
            trace_pt q;
            q.lam = rc == TRIKE_OK ? tr->sp.md.mode[best].eigenvalue : 0;
            if (rc == TRIKE_OK && trace_solve_on_line(tr, 1, 0.5 * (a + b), Y, &q) == TRIKE_OK) {
                char label[48];
                rc = label_at(tr, q.X, Y, q.lam, label);
                if (rc == TRIKE_OK) rc = add_seed(ss, q.X, Y, q.lam, label);
            }
        }
        if (rc != TRIKE_OK)
            return rc;
    }
    return TRIKE_OK;
}

/* seeds on the curve just traced are used */
static void mark_used(const tracer *tr, seeds *ss)
{
    for (int k = 0; k < ss->n; k++)
        for (int i = 0; !ss->s[k].used && i < tr->npts; i++)
            if (hypot(tr->pt[i][0] - ss->s[k].X, tr->pt[i][1] - ss->s[k].Y) < 1e-7 &&
                cabs(tr->lam[i] - ss->s[k].lam) <= 1e-5 * cabs(ss->s[k].lam) + 1e-9)
                ss->s[k].used = 1;
}

/* from each unused seed, a curve; the folds and meetings found on it; each curve's eigenvalues
   into lams[curve] (for the crossings) */
static int trace_all(tracer *tr, seeds *ss, trike_boundary *out, double complex ***lams)
{
    for (int k = 0; k < ss->n; k++) {
        if (ss->s[k].used)
            continue;
        trace_pt sd;
        sd.lam = ss->s[k].lam;
        /* the seed corrected on its line: p fixed (a sweep's), or u fixed (an edge's) */
        const int on_edge = ss->s[k].Y == 0.0 || ss->s[k].Y == 1.0;
        int rc = trace_solve_on_line(tr, on_edge ? 1 : 0, ss->s[k].X, ss->s[k].Y, &sd);
        if (rc == TRIKE_ENOCONV) {
            ss->s[k].used = 1;
            continue;
        }
        if (rc != TRIKE_OK)
            return rc;
        tr->oscillatory = sd.osc;
        /* the curve is named by its mode where it starts (the sweep names a branch once) */
        if ((rc = label_at(tr, sd.X, sd.Y, sd.lam, ss->s[k].label)) != TRIKE_OK)
            return rc;
        const int f0 = tr->nfolds;
        trike_boundary_end end[2];
        if ((rc = trace_curve(tr, &sd, end)) != TRIKE_OK)
            return rc;
        for (int f = f0; f < tr->nfolds; f++)
            tr->fold[f].curve = out->ncurves;
        for (int e = 0; e < 2; e++) { /* a meeting with a real mode is where a band closes */
            if (end[e] != TRIKE_BEND_REAL)
                continue;
            const double *q = tr->pt[e ? tr->npts - 1 : 0];
            if ((rc = trace_add_fold(tr, q[0], q[1], out->ncurves, TRIKE_FOLD_MEETING)) != TRIKE_OK)
                return rc;
        }
        mark_used(tr, ss);
        ss->s[k].used = 1;
        double complex **nl = realloc(*lams, (size_t)(out->ncurves + 1) * sizeof *nl);
        if (!nl)
            return TRIKE_ENOMEM;
        *lams = nl;
        nl[out->ncurves] = malloc((size_t)tr->npts * sizeof **nl);
        if (!nl[out->ncurves])
            return TRIKE_ENOMEM;
        memcpy(nl[out->ncurves], tr->lam, (size_t)tr->npts * sizeof **nl);
        if ((rc = trace_keep(tr, ss->s[k].label, tr->oscillatory, end, out)) != TRIKE_OK) {
            free(nl[out->ncurves]);
            return rc;
        }
    }
    return TRIKE_OK;
}

/* segments a0-a1 and b0-b1 intersect: the fraction along a in *t */
static int segments_cross(const double *a0, const double *a1, const double *b0, const double *b1, double *t)
{
    const double rx = a1[0] - a0[0], ry = a1[1] - a0[1], sx = b1[0] - b0[0], sy = b1[1] - b0[1];
    const double den = rx * sy - ry * sx;
    if (den == 0.0)
        return 0;
    const double qx = b0[0] - a0[0], qy = b0[1] - a0[1];
    const double ta = (qx * sy - qy * sx) / den, tb = (qx * ry - qy * rx) / den;
    *t = ta;
    return ta >= 0 && ta <= 1 && tb >= 0 && tb <= 1;
}

/* Newton on (Re lambda_a, Re lambda_b) = 0 from (X, Y) */
static int solve_crossing(tracer *tr, double X, double Y, double complex la, double complex lb, double *xo,
                          double *yo)
{
    for (int it = 0; it < 30; it++) {
        trace_pt pa = {.lam = la}, pb = {.lam = lb};
        int rc = eig_eval(tr, X, Y, &pa);
        if (rc == TRIKE_OK) rc = eig_eval(tr, X, Y, &pb);
        if (rc != TRIKE_OK)
            return rc;
        if (cabs(pa.lam - pb.lam) == 0.0)
            return TRIKE_ENOCONV; /* the same eigenvalue: not a crossing of two */
        la = pa.lam, lb = pb.lam;
        const double det = pa.gX * pb.gY - pa.gY * pb.gX;
        if (det == 0.0)
            return TRIKE_ENOCONV;
        const double dX = -(pa.H * pb.gY - pa.gY * pb.H) / det, dY = -(pa.gX * pb.H - pb.gX * pa.H) / det;
        X += dX;
        Y += dY;
        if (fabs(dX) <= trace_tol(tr, 0, X) && fabs(dY) <= trace_tol(tr, 1, Y)) {
            *xo = X;
            *yo = Y;
            return TRIKE_OK;
        }
    }
    return TRIKE_ENOCONV;
}

/* the crossings of curves of different eigenvalues (lams: each curve's) */
static int crossings(tracer *tr, double complex **lams, trike_boundary *out)
{
    for (int a = 0; a < out->ncurves; a++)
        for (int b = a + 1; b < out->ncurves; b++) {
            const trike_boundary_curve *ca = &out->curve[a], *cb = &out->curve[b];
            for (int i = 0; i + 1 < ca->npts; i++)
                for (int j = 0; j + 1 < cb->npts; j++) {
                    double a0[2], a1[2], b0[2], b1[2], t;
                    for (int q = 0; q < 2; q++) {
                        a0[q] = (ca->pt[i][q] - tr->lo[q]) / tr->span[q];
                        a1[q] = (ca->pt[i + 1][q] - tr->lo[q]) / tr->span[q];
                        b0[q] = (cb->pt[j][q] - tr->lo[q]) / tr->span[q];
                        b1[q] = (cb->pt[j + 1][q] - tr->lo[q]) / tr->span[q];
                    }
                    if (!segments_cross(a0, a1, b0, b1, &t))
                        continue;
                    double X = 0.0, Y = 0.0;
                    const double complex la = lams[a][i] + t * (lams[a][i + 1] - lams[a][i]);
                    int rc = solve_crossing(tr, a0[0] + t * (a1[0] - a0[0]), a0[1] + t * (a1[1] - a0[1]), la,
                                            lams[b][j], &X, &Y);
                    if (rc == TRIKE_ENOCONV)
                        continue;
                    if (rc != TRIKE_OK)
                        return rc;
                    trike_boundary_crossing *nc = realloc(out->cross, (size_t)(out->ncross + 1) * sizeof *nc);
                    if (!nc)
                        return TRIKE_ENOMEM;
                    out->cross = nc;
                    nc[out->ncross++] = (trike_boundary_crossing){tr->lo[0] + X * tr->span[0],
                                                                  tr->lo[1] + Y * tr->span[1], {a, b}};
                }
        }
    return TRIKE_OK;
}

static int check_opts(const trike_design_param *params, int np, const trike_boundary_opts *o)
{
    if (np < 1 || np > 2 || !o || !(o->umin >= 0.0 && o->umax > o->umin && isfinite(o->umax)))
        return TRIKE_EINVAL;
    if (o->nspeeds < 0 || o->nspeeds == 1 || o->nseeds < 0 || o->nseeds == 1 || o->rtol < 0 || o->max_step < 0 ||
        o->threads < 0)
        return TRIKE_EINVAL;
    for (int k = 0; k < np; k++)
        if (!params[k].key[0] || !(params[k].lo < params[k].hi) || !isfinite(params[k].hi - params[k].lo))
            return TRIKE_EINVAL;
    return np == 2 && !strcmp(params[0].key, params[1].key) ? TRIKE_EINVAL : TRIKE_OK;
}

static void fill_head(const trike_model *model, const trike_design_param *params, int np,
                      const trike_boundary_opts *o, trike_boundary *out)
{
    out->nparams = np;
    for (int k = 0; k < np; k++) {
        out->param[k] = params[k];
        snprintf(out->unit[k], sizeof out->unit[k], "%s", trike_param_unit(model, params[k].key));
    }
    out->umin = o->umin;
    out->umax = o->umax;
    snprintf(out->model_name, sizeof out->model_name, "%s", trike_model_name(model));
}

int trike_boundary_run(const trike_model *model, const trike_design_param *params, int nparams,
                       const trike_boundary_opts *opts, trike_boundary *out, trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    if (diag)
        memset(diag, 0, sizeof *diag);
    int rc = check_opts(params, nparams, opts);
    if (rc != TRIKE_OK)
        return rc;
    fill_head(model, params, nparams, opts, out);
    if (nparams == 2) {
        rc = study_boundary2(model, params, opts, out, diag);
        if (rc != TRIKE_OK)
            trike_boundary_free(out);
        return rc;
    }
    tracer tr = {.eval = eig_eval, .diag = diag, .folds = 1};
    tr.lo[0] = params[0].lo, tr.span[0] = params[0].hi - params[0].lo, tr.hi[0] = params[0].hi;
    tr.lo[1] = opts->umin, tr.span[1] = opts->umax - opts->umin, tr.hi[1] = opts->umax;
    tr.rtol = opts->rtol > 0 ? opts->rtol : 1e-12;
    tr.max_step = opts->max_step > 0 ? opts->max_step : 0.02;
    tr.nseeds = opts->nseeds ? opts->nseeds : 11;
    const int ns = opts->nspeeds ? opts->nspeeds : 100;
    const char *key = params[0].key;
    double *us = malloc((size_t)ns * sizeof *us);
    rc = us ? study_point_alloc(&tr.sp, model, &key, 1) : TRIKE_ENOMEM;
    for (int i = 0; us && i < ns; i++)
        us[i] = i == ns - 1 ? opts->umax : opts->umin + tr.span[1] * i / (ns - 1);
    seeds ss = {0};
    double complex **lams = NULL;
    long neig = 0;
    if (rc == TRIKE_OK) rc = sweep_seeds(&tr, us, ns, &ss, &neig);
    if (rc == TRIKE_OK) rc = edge_seeds(&tr, &ss);
    if (rc == TRIKE_OK) rc = trace_all(&tr, &ss, out, &lams);
    if (rc == TRIKE_OK) rc = crossings(&tr, lams, out);
    for (int f = 0; rc == TRIKE_OK && f < tr.nfolds; f++) { /* folds in physical units */
        tr.fold[f].p = tr.lo[0] + tr.fold[f].p * tr.span[0];
        tr.fold[f].u = tr.lo[1] + tr.fold[f].u * tr.span[1];
    }
    out->fold = tr.fold;
    out->nfolds = tr.nfolds;
    /* a real mode's curve stalls where an oscillatory one meets it (its eigenvalue is double
       there): that end is the meeting */
    for (int c = 0; rc == TRIKE_OK && c < out->ncurves; c++)
        for (int e = 0; e < 2; e++) {
            const trike_boundary_curve *cv = &out->curve[c];
            const double *q = cv->pt[e ? cv->npts - 1 : 0];
            for (int f = 0; cv->end[e] == TRIKE_BEND_STALLED && f < out->nfolds; f++)
                if (out->fold[f].kind == TRIKE_FOLD_MEETING &&
                    hypot((q[0] - out->fold[f].p) / tr.span[0], (q[1] - out->fold[f].u) / tr.span[1]) < 1e-6)
                    out->curve[c].end[e] = TRIKE_BEND_REAL;
        }
    out->neig = neig + tr.sp.neig;
    for (int c = 0; lams && c < out->ncurves; c++)
        free(lams[c]);
    free(lams);
    free(ss.s);
    free(tr.pt);
    free(tr.lam);
    free(us);
    study_point_free(&tr.sp);
    if (rc != TRIKE_OK)
        trike_boundary_free(out);
    return rc;
}

int trike_boundary_shade(const trike_model *model, const trike_boundary *b, int nx, int ny, unsigned char *out,
                         trike_diag *diag)
{
    if (nx < 2 || ny < 2)
        return TRIKE_EINVAL;
    const char *keys[2] = {b->param[0].key, b->nparams == 2 ? b->param[1].key : NULL};
    study_point sp;
    int rc = study_point_alloc(&sp, model, keys, b->nparams);
    const int nu = b->nparams == 2 ? 40 : 1;
    for (int i = 0; rc == TRIKE_OK && i < nx; i++) /* p slowest: a model a column (one parameter) */
        for (int j = 0; rc == TRIKE_OK && j < ny; j++) {
            double p[2] = {b->param[0].lo + (b->param[0].hi - b->param[0].lo) * i / (nx - 1), 0};
            const double y = b->nparams == 2 ? b->param[1].lo + (b->param[1].hi - b->param[1].lo) * j / (ny - 1)
                                             : b->umin + (b->umax - b->umin) * j / (ny - 1);
            if (b->nparams == 2)
                p[1] = y;
            unsigned char bad = 0;
            for (int q = 0; rc == TRIKE_OK && q < nu && !bad; q++) {
                const double u = b->nparams == 2 ? b->umin + (b->umax - b->umin) * q / (nu - 1) : y;
                rc = study_point_modes(&sp, p, u, diag);
                for (int m = 0; rc == TRIKE_OK && m < sp.md.count; m++)
                    bad |= creal(sp.md.mode[m].eigenvalue) > sp.md.mode[m].rounding_level;
            }
            out[(size_t)j * nx + i] = bad;
        }
    study_point_free(&sp);
    return rc;
}
