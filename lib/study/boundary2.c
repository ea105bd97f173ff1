/* The stability boundary of two parameters (trike/design.h: trike_boundary_run; theory.md
 * 13.3): the zero set of the margin
 *     F(p1, p2) = max over u in [umin, umax] of max Re lambda(u; p1, p2)
 * (lib/study/margin.c with the requirement "stable"), traced by the same continuation as one
 * parameter's curves (lib/study/trace.c) with F's gradient from the envelope theorem,
 * dF/dp = d Re lambda/dp at the maximiser. F is smooth except where its maximiser jumps (from a
 * window end to a fold inside it, or between modes); there the boundary has a corner, which the
 * corrector turns because it uses the gradient of the piece it lands on. Seeds: sign changes of
 * F between neighbours on the grid lines p1 = const of an nseeds x nseeds grid, solved on the
 * line; the traced curves pass exactly through those lines (points added there), so a seed on
 * one is found and skipped.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "study/margin.h"
#include "study/trace.h"

static int margin_eval(tracer *tr, double X, double Y, trace_pt *p)
{
    const double par[2] = {tr->lo[0] + X * tr->span[0], tr->lo[1] + Y * tr->span[1]};
    study_margin m;
    int rc = study_margin_eval(&tr->sp, par, tr->req, tr->us, tr->ns, 1, 0, &m, tr->diag);
    tr->nsweeps++;
    if (rc != TRIKE_OK)
        return rc;
    p->X = X;
    p->Y = Y;
    p->H = m.G;
    p->gX = m.grad[0] * tr->span[0];
    p->gY = m.grad[1] * tr->span[1];
    p->lam = m.lam;
    p->dlX = p->dlY = 0;
    p->osc = 0;
    p->gap = INFINITY;
    p->scale = m.scale;
    return TRIKE_OK;
}

typedef struct {
    double X, Y;
    int used;
} seed2;

/* F's sign changes between neighbours along the grid's lines X_j and Y_i, each solved on its
   line (Newton, else bisection) */
static int seeds_of(tracer *tr, seed2 **out, int *nout)
{
    const int m = tr->nseeds;
    double *F = malloc((size_t)m * m * sizeof *F);
    seed2 *s = malloc(2 * (size_t)m * m * sizeof *s);
    int rc = F && s ? TRIKE_OK : TRIKE_ENOMEM, n = 0;
    for (int j = 0; rc == TRIKE_OK && j < m; j++)
        for (int i = 0; rc == TRIKE_OK && i < m; i++) {
            trace_pt p;
            rc = margin_eval(tr, (double)j / (m - 1), (double)i / (m - 1), &p);
            F[j * m + i] = p.H;
        }
    for (int axis = 0; axis < 2; axis++) /* 0: along Y on X_j; 1: along X on Y_j */
        for (int j = 0; rc == TRIKE_OK && j < m; j++)
            for (int i = 0; rc == TRIKE_OK && i + 1 < m; i++) {
                const double fa = axis ? F[i * m + j] : F[j * m + i], fb = axis ? F[(i + 1) * m + j] : F[j * m + i + 1];
                if ((fa >= 0) == (fb >= 0))
                    continue;
                double a = (double)i / (m - 1), b = (double)(i + 1) / (m - 1);
                const double line = (double)j / (m - 1);
                trace_pt q;
                const double X = axis ? 0.5 * (a + b) : line, Y = axis ? line : 0.5 * (a + b);
                /* on X_j (axis 0) Y is solved (fix X: 0), on Y_j X is (fix Y: 1) */
                if (trace_solve_on_line(tr, axis, X, Y, &q) == TRIKE_OK && (axis ? q.X : q.Y) >= a &&
                    (axis ? q.X : q.Y) <= b) {
                    s[n++] = axis ? (seed2){q.X, line, 0} : (seed2){line, q.Y, 0};
                    continue;
                }
                for (int it = 0; it < 60 && rc == TRIKE_OK && b - a > trace_tol(tr, axis ? 0 : 1, a); it++) {
                    const double c = 0.5 * (a + b);
                    if ((rc = margin_eval(tr, axis ? c : line, axis ? line : c, &q)) == TRIKE_OK) {
                        if ((q.H >= 0) == (fa >= 0)) a = c; else b = c;
                    }
                }
                s[n++] = axis ? (seed2){0.5 * (a + b), line, 0} : (seed2){line, 0.5 * (a + b), 0};
            }
    free(F);
    if (rc != TRIKE_OK) {
        free(s);
        return rc;
    }
    *out = s;
    *nout = n;
    return TRIKE_OK;
}

int study_boundary2(const trike_model *model, const trike_design_param *params, const trike_boundary_opts *o,
                    trike_boundary *out, trike_diag *diag)
{
    static const trike_require stable = {TRIKE_REQUIRE_STABLE, 0.0, ""};
    tracer tr = {.diag = diag, .req = &stable, .eval = margin_eval, .grid_y = 1};
    for (int k = 0; k < 2; k++) {
        tr.lo[k] = params[k].lo;
        tr.span[k] = params[k].hi - params[k].lo;
        tr.hi[k] = params[k].hi;
    }
    tr.rtol = o->rtol > 0 ? o->rtol : 1e-12;
    tr.max_step = o->max_step > 0 ? o->max_step : 0.02;
    tr.nseeds = o->nseeds ? o->nseeds : 11;
    tr.ns = o->nspeeds ? o->nspeeds : 100;
    double *us = malloc((size_t)tr.ns * sizeof *us);
    for (int i = 0; us && i < tr.ns; i++)
        us[i] = i == tr.ns - 1 ? o->umax : o->umin + (o->umax - o->umin) * i / (tr.ns - 1);
    tr.us = us;
    const char *keys[2] = {params[0].key, params[1].key};
    int rc = us ? study_point_alloc(&tr.sp, model, keys, 2) : TRIKE_ENOMEM, ns = 0;
    seed2 *s = NULL;
    if (rc == TRIKE_OK) rc = seeds_of(&tr, &s, &ns);
    for (int k = 0; rc == TRIKE_OK && k < ns; k++) {
        if (s[k].used)
            continue;
        trace_pt sd;
        if ((rc = margin_eval(&tr, s[k].X, s[k].Y, &sd)) != TRIKE_OK)
            break;
        trike_boundary_end end[2];
        if ((rc = trace_curve(&tr, &sd, end)) != TRIKE_OK ||
            (rc = trace_keep(&tr, "stable over the speeds", 0, end, out)) != TRIKE_OK)
            break;
        for (int q = 0; q < ns; q++) /* the seeds this curve passes through */
            for (int i = 0; !s[q].used && i < tr.npts; i++)
                if (hypot(tr.pt[i][0] - s[q].X, tr.pt[i][1] - s[q].Y) < 1e-7)
                    s[q].used = 1;
        s[k].used = 1;
    }
    out->neig = tr.sp.neig;
    out->nsweeps = tr.nsweeps;
    free(s);
    free(tr.pt);
    free(tr.lam);
    free(tr.fold);
    free(us);
    study_point_free(&tr.sp);
    return rc;
}
