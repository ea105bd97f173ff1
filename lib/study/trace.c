/* Pseudo-arclength continuation of H(X, Y) = 0 (lib/study/trace.h; theory.md 13.2).
 *
 * Predictor: a step ds along the unit tangent t = (-H_Y, H_X) / |grad H|, oriented as the last
 * one (H. B. Keller, "Numerical solution of bifurcation and nonlinear eigenvalue problems",
 * 1977). Corrector: Newton's method on H = 0 together with t . (x - x_pred) = 0, which stays
 * well posed where the curve turns back (a fold, H_Y = 0 in one parameter). A step is accepted
 * when Newton converges (|dx| below the tolerance, relative in the point's own units), the point
 * lies within 2 ds and the eigenvalue followed is the one predicted (nearer to it than half its
 * distance to any other, and of the same kind, oscillatory or real); otherwise ds is halved.
 * ds grows 1.5 times after an easy step (<= 3 iterations) up to max_step, shrinks after a hard
 * one. The curve ends where it leaves the unit square (the exit point solved on the side),
 * where it closes on its start, where an oscillatory eigenvalue's frequency goes to zero on it,
 * or where ds falls below 1e-10 (stalled).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "study/trace.h"

int trace_push(tracer *tr, const trace_pt *p)
{
    if (tr->npts == tr->cap) {
        const int cap = tr->cap ? 2 * tr->cap : 256;
        double(*pt)[2] = realloc(tr->pt, (size_t)cap * sizeof *pt);
        if (pt)
            tr->pt = pt;
        double complex *lam = pt ? realloc(tr->lam, (size_t)cap * sizeof *lam) : NULL;
        if (!pt || !lam)
            return TRIKE_ENOMEM;
        tr->lam = lam;
        tr->cap = cap;
    }
    tr->pt[tr->npts][0] = p->X;
    tr->pt[tr->npts][1] = p->Y;
    tr->lam[tr->npts++] = p->lam;
    return TRIKE_OK;
}

double trace_tol(const tracer *tr, int k, double x)
{
    const double v = tr->lo[k] + x * tr->span[k];
    return tr->rtol * fmax(fabs(v), 1e-3 * tr->span[k]) / tr->span[k];
}

/* a converged Newton iterate is a root: the next step would be as small, and H is small
   against the eigenvalues' scale (an iteration stopped short at a kink of H, where its gradient
   is unbounded, as where a real pair turns complex, is neither) */
static int root_ok(const trace_pt *p, double g, double tol)
{
    return fabs(p->H) <= 10.0 * g * tol && fabs(p->H) <= 1e-7 * p->scale + 1e-300;
}

int trace_solve_on_line(tracer *tr, int fix, double X, double Y, trace_pt *p)
{
    for (int it = 0; it < 30; it++) {
        int rc = tr->eval(tr, X, Y, p);
        if (rc != TRIKE_OK)
            return rc;
        const double g = fix == 0 ? p->gY : p->gX;
        if (g == 0.0 || !isfinite(p->H))
            return TRIKE_ENOCONV;
        const double d = -p->H / g;
        if (fix == 0) Y += d; else X += d;
        if (fabs(d) <= trace_tol(tr, fix == 0 ? 1 : 0, fix == 0 ? Y : X)) {
            /* converged where H is 0: the next step would be as small (a step cut short by a
               kink of H, where its gradient jumps, is not a root) */
            if ((rc = tr->eval(tr, X, Y, p)) != TRIKE_OK)
                return rc;
            const double gn = fix == 0 ? p->gY : p->gX;
            return root_ok(p, fabs(gn), trace_tol(tr, fix == 0 ? 1 : 0, fix == 0 ? Y : X)) ? TRIKE_OK : TRIKE_ENOCONV;
        }
        if (fabs(d) > 0.5) /* far outside the window */
            return TRIKE_ENOCONV;
    }
    return TRIKE_ENOCONV;
}

/* Newton on H = 0, t . (x - x0) = 0 from the predicted point x0; iterations in *iters */
static int correct(tracer *tr, double X0, double Y0, double tX, double tY, trace_pt *p, int *iters)
{
    double X = X0, Y = Y0;
    for (int it = 0; it < 12; it++) {
        int rc = tr->eval(tr, X, Y, p);
        if (rc != TRIKE_OK)
            return rc;
        const double r0 = p->H, r1 = tX * (X - X0) + tY * (Y - Y0), det = p->gX * tY - p->gY * tX;
        if (det == 0.0 || !isfinite(det) || !isfinite(r0))
            return TRIKE_ENOCONV;
        const double dX = -(r0 * tY - p->gY * r1) / det, dY = -(p->gX * r1 - tX * r0) / det;
        X += dX;
        Y += dY;
        *iters = it + 1;
        if (fabs(dX) <= trace_tol(tr, 0, X) && fabs(dY) <= trace_tol(tr, 1, Y)) {
            if ((rc = tr->eval(tr, X, Y, p)) != TRIKE_OK) /* and H is 0 there (see trace_solve_on_line) */
                return rc;
            const double tol = fmax(trace_tol(tr, 0, X), trace_tol(tr, 1, Y));
            return root_ok(p, hypot(p->gX, p->gY), tol) ? TRIKE_OK : TRIKE_ENOCONV;
        }
        if (fabs(dX) + fabs(dY) > 1.0)
            return TRIKE_ENOCONV;
    }
    return TRIKE_ENOCONV;
}

static void tangent(const trace_pt *p, double ref_x, double ref_y, double *tX, double *tY)
{
    const double n = hypot(p->gX, p->gY);
    *tX = -p->gY / n;
    *tY = p->gX / n;
    if (*tX * ref_x + *tY * ref_y < 0) {
        *tX = -*tX;
        *tY = -*tY;
    }
}

int trace_keep(tracer *tr, const char *mode, int oscillatory, const trike_boundary_end *end, trike_boundary *out)
{
    trike_boundary_curve *nc = realloc(out->curve, (size_t)(out->ncurves + 1) * sizeof *nc);
    if (!nc)
        return TRIKE_ENOMEM;
    out->curve = nc;
    trike_boundary_curve *c = &nc[out->ncurves];
    memset(c, 0, sizeof *c);
    if (!(c->pt = malloc((size_t)tr->npts * sizeof *c->pt)))
        return TRIKE_ENOMEM;
    out->ncurves++;
    snprintf(c->mode, sizeof c->mode, "%s", mode);
    c->oscillatory = oscillatory;
    c->npts = tr->npts;
    for (int i = 0; i < tr->npts; i++)
        for (int q = 0; q < 2; q++) {
            const double v = tr->pt[i][q];
            c->pt[i][q] = v == 0.0 ? tr->lo[q] : v == 1.0 ? tr->hi[q] : tr->lo[q] + v * tr->span[q];
        }
    c->end[0] = end[0];
    c->end[1] = end[1];
    return TRIKE_OK;
}

int trace_add_fold(tracer *tr, double X, double Y, int curve, trike_boundary_fold_kind kind)
{
    if (tr->nfolds == tr->fcap) {
        const int cap = tr->fcap ? 2 * tr->fcap : 8;
        trike_boundary_fold *nf = realloc(tr->fold, (size_t)cap * sizeof *nf);
        if (!nf)
            return TRIKE_ENOMEM;
        tr->fold = nf;
        tr->fcap = cap;
    }
    tr->fold[tr->nfolds++] = (trike_boundary_fold){X, Y, curve, kind};
    return TRIKE_OK;
}

/* the fold between a and b (H_Y changes sign; one parameter): on the curve parametrised by Y
   (X solved at fixed Y, well posed there: H_X != 0), the root of H_Y in Y by Illinois */
static int locate_fold(tracer *tr, const trace_pt *a, const trace_pt *b)
{
    trace_pt pa = *a, pb = *b, pc;
    int side = 0;
    double ya = a->Y, yb = b->Y, fa = a->gY, fb = b->gY, xc = 0.5 * (a->X + b->X);
    for (int it = 0; it < 60 && fabs(yb - ya) > trace_tol(tr, 1, ya); it++) {
        double yc = (ya * fb - yb * fa) / (fb - fa);
        if (!(yc > fmin(ya, yb) && yc < fmax(ya, yb)))
            yc = 0.5 * (ya + yb);
        pc.lam = pa.lam;
        int rc = trace_solve_on_line(tr, 1, xc, yc, &pc);
        if (rc == TRIKE_ENOCONV)
            break; /* keep the bracket's better end */
        if (rc != TRIKE_OK)
            return rc;
        xc = pc.X;
        if ((pc.gY > 0) == (fa > 0)) {
            ya = yc, fa = pc.gY, pa = pc;
            if (side == -1) fb *= 0.5;
            side = -1;
        } else {
            yb = yc, fb = pc.gY, pb = pc;
            if (side == 1) fa *= 0.5;
            side = 1;
        }
    }
    const trace_pt *f = fabs(pa.gY) < fabs(pb.gY) ? &pa : &pb;
    return trace_add_fold(tr, f->X, f->Y, -1, TRIKE_FOLD);
}

/* the exact points where the segment a -> b crosses the seed grid's lines X_j (axis 0) or
   Y_j (axis 1), solved on the line */
static int grid_axis(tracer *tr, const trace_pt *a, const trace_pt *b, int axis)
{
    const double m = tr->nseeds - 1;
    const double va = axis ? a->Y : a->X, vb = axis ? b->Y : b->X;
    const double x0 = fmin(va, vb), x1 = fmax(va, vb);
    const int j0 = (int)ceil(x0 * m), j1 = (int)floor(x1 * m);
    for (int jj = 0; jj <= j1 - j0; jj++) {
        const int j = va < vb ? j0 + jj : j1 - jj;
        const double xj = j / m;
        if (!(xj > x0 && xj < x1))
            continue;
        const double w = (xj - va) / (vb - va);
        trace_pt q;
        q.lam = a->lam + w * (b->lam - a->lam);
        const double X = axis ? a->X + w * (b->X - a->X) : xj, Y = axis ? xj : a->Y + w * (b->Y - a->Y);
        if (trace_solve_on_line(tr, axis, X, Y, &q) != TRIKE_OK)
            continue;
        const double other = axis ? q.X : q.Y, want = axis ? X : Y, span = axis ? fabs(b->X - a->X) : fabs(b->Y - a->Y);
        if (fabs(other - want) > 2 * span + 1e-9)
            continue; /* another root of the line */
        if (axis) q.Y = xj; else q.X = xj; /* exactly the grid's value */
        int rc = trace_push(tr, &q);
        if (rc != TRIKE_OK)
            return rc;
    }
    return TRIKE_OK;
}

/* the grid's points between a and b: on the lines X_j, and Y_j too for two parameters (in the
   order the segment meets them is not needed: a point on each line, the curve's own order is
   kept by the step being short) */
static int grid_points(tracer *tr, const trace_pt *a, const trace_pt *b)
{
    if (tr->nseeds < 2)
        return TRIKE_OK;
    int rc = grid_axis(tr, a, b, 0);
    return rc == TRIKE_OK && tr->grid_y ? grid_axis(tr, a, b, 1) : rc;
}

/* where the step a -> b leaves the unit square: the side crossed first, and the point on it */
static int exit_point(tracer *tr, const trace_pt *a, const trace_pt *b, trace_pt *e)
{
    double best = 2.0;
    int side = -1;
    const double lim[4] = {0.0, 1.0, 0.0, 1.0};
    for (int s = 0; s < 4; s++) {
        const double va = s < 2 ? a->X : a->Y, vb = s < 2 ? b->X : b->Y;
        if ((vb - lim[s]) * (va - lim[s]) < 0 || (vb == lim[s] && va != lim[s])) {
            const double w = (lim[s] - va) / (vb - va);
            if (w < best) {
                best = w;
                side = s;
            }
        }
    }
    if (side < 0)
        return TRIKE_ENOCONV;
    e->lam = a->lam + best * (b->lam - a->lam);
    const double X = a->X + best * (b->X - a->X), Y = a->Y + best * (b->Y - a->Y);
    /* on an X side (p at its range's end) Y is solved, on a Y side X */
    int rc = side < 2 ? trace_solve_on_line(tr, 0, lim[side], Y, e) : trace_solve_on_line(tr, 1, X, lim[side], e);
    if (rc == TRIKE_OK) {
        if (side < 2) e->X = lim[side]; else e->Y = lim[side];
    }
    return rc;
}

/* accepts a corrected step from a to b predicted at lam_pred */
static int acceptable(const tracer *tr, const trace_pt *a, const trace_pt *b, double complex lam_pred, double ds)
{
    if (hypot(b->X - a->X, b->Y - a->Y) > 2.0 * ds)
        return 0;
    if (tr->eval != NULL && tr->req) /* two parameters: the margin has no eigenvalue to keep */
        return 1;
    if (b->osc != tr->oscillatory)
        return 0;
    return !(cabs(b->lam - lam_pred) > 0.5 * b->gap);
}

/* one direction from the seed: pushes the points after it; its end in *end */
static int trace_dir(tracer *tr, const trace_pt *seed, double dir, trike_boundary_end *end)
{
    trace_pt a = *seed, b;
    double tX, tY, ds = fmin(0.25 * tr->max_step, 0.005);
    tangent(&a, 0, 0, &tX, &tY);
    tX *= dir;
    tY *= dir;
    double max_im = fabs(cimag(a.lam));
    for (int steps = 0; steps < 100000; steps++) {
        if ((a.X <= 0 && tX < 0) || (a.X >= 1 && tX > 0) || (a.Y <= 0 && tY < 0) || (a.Y >= 1 && tY > 0)) {
            *end = TRIKE_BEND_EDGE; /* on the window's side, going out */
            return TRIKE_OK;
        }
        const double pX = a.X + ds * tX, pY = a.Y + ds * tY;
        const double complex lam_pred = a.lam + ds * (a.dlX * tX + a.dlY * tY);
        b.lam = lam_pred;
        int iters = 0, rc = correct(tr, pX, pY, tX, tY, &b, &iters);
        if (rc != TRIKE_OK && rc != TRIKE_ENOCONV && rc != TRIKE_EMODEL && rc != TRIKE_ESINGULAR)
            return rc;
        if (rc != TRIKE_OK || !acceptable(tr, &a, &b, lam_pred, ds)) {
            ds *= 0.5;
            if (ds < 1e-10) {
                /* an oscillatory mode whose frequency went to zero on the curve: it ends on a
                   real mode's critical speed */
                *end = tr->oscillatory && !tr->req && fabs(cimag(a.lam)) < 1e-3 * max_im ? TRIKE_BEND_REAL
                                                                                       : TRIKE_BEND_STALLED;
                return TRIKE_OK;
            }
            continue;
        }
        max_im = fmax(max_im, fabs(cimag(b.lam)));
        if (b.X < 0 || b.X > 1 || b.Y < 0 || b.Y > 1) {
            trace_pt e;
            if ((rc = exit_point(tr, &a, &b, &e)) == TRIKE_OK) {
                if ((rc = grid_points(tr, &a, &e)) != TRIKE_OK || (rc = trace_push(tr, &e)) != TRIKE_OK)
                    return rc;
                *end = TRIKE_BEND_EDGE;
                return TRIKE_OK;
            }
            if (rc != TRIKE_ENOCONV)
                return rc;
            ds *= 0.5; /* the side's point not found from here: closer */
            if (ds < 1e-10) {
                *end = TRIKE_BEND_STALLED;
                return TRIKE_OK;
            }
            continue;
        }
        double nX, nY;
        tangent(&b, tX, tY, &nX, &nY);
        if (tr->folds && (nX > 0) != (tX > 0) && (rc = locate_fold(tr, &a, &b)) != TRIKE_OK)
            return rc;
        if ((rc = grid_points(tr, &a, &b)) != TRIKE_OK || (rc = trace_push(tr, &b)) != TRIKE_OK)
            return rc;
        /* closed: back within a step of the seed after going away */
        if (steps > 4 && hypot(b.X - seed->X, b.Y - seed->Y) < 1.5 * ds &&
            (seed->X - b.X) * nX + (seed->Y - b.Y) * nY > 0) {
            if ((rc = grid_points(tr, &b, seed)) != TRIKE_OK || (rc = trace_push(tr, seed)) != TRIKE_OK)
                return rc;
            *end = TRIKE_BEND_CLOSED;
            return TRIKE_OK;
        }
        a = b;
        tX = nX;
        tY = nY;
        ds = iters <= 3 ? fmin(1.5 * ds, tr->max_step) : iters >= 6 ? 0.7 * ds : ds;
    }
    *end = TRIKE_BEND_STALLED;
    return TRIKE_OK;
}

int trace_curve(tracer *tr, const trace_pt *seed, trike_boundary_end end[2])
{
    tr->npts = 0;
    trike_boundary_end e0 = TRIKE_BEND_STALLED, e1 = TRIKE_BEND_STALLED;
    const int f0 = tr->nfolds;
    int rc = trace_dir(tr, seed, -1.0, &e0);
    if (rc != TRIKE_OK)
        return rc;
    /* backward points reversed, then the seed, then forward */
    for (int i = 0, j = tr->npts - 1; i < j; i++, j--) {
        double t0 = tr->pt[i][0], t1 = tr->pt[i][1];
        double complex tl = tr->lam[i];
        tr->pt[i][0] = tr->pt[j][0], tr->pt[i][1] = tr->pt[j][1], tr->lam[i] = tr->lam[j];
        tr->pt[j][0] = t0, tr->pt[j][1] = t1, tr->lam[j] = tl;
    }
    if (e0 == TRIKE_BEND_CLOSED) { /* went round: the seed closes it */
        end[0] = end[1] = TRIKE_BEND_CLOSED;
        return trace_push(tr, seed);
    }
    (void)f0;
    if ((rc = trace_push(tr, seed)) != TRIKE_OK)
        return rc;
    rc = trace_dir(tr, seed, 1.0, &e1);
    end[0] = e0;
    end[1] = e1;
    return rc;
}
