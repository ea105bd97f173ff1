/* The sweep's critical speeds between tracked points, and its branches' labels
 * (model/sweep_impl.h; theory.md 10.2). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/sweep_impl.h"

/* ---- critical speeds ----------------------------------------------------------------------- */

/* the eigenvalue at u nearest to the guess g (all of them in buf, its index in *at) */
static int nearest_at(ctx *c, double u, double complex g, double complex *out, double complex *buf, int *at)
{
    int rc = trike_sweep_point(c, u, buf, NULL, NULL);
    if (rc != TRIKE_OK)
        return rc;
    int best = 0;
    for (int i = 1; i < c->n; i++)
        if (cabs(buf[i] - g) < cabs(buf[best] - g))
            best = i;
    *out = buf[best];
    *at = best;
    return TRIKE_OK;
}

static int nearest(ctx *c, double u, double complex g, double complex *out, double complex *buf)
{
    int at;
    return nearest_at(c, u, g, out, buf, &at);
}

/* the discriminant of the pair nearest g at u: Im^2 of a complex eigenvalue, -(gap/2)^2 of a
   real one and the nearest other real one; *out the eigenvalue nearest g */
static int discriminant(ctx *c, double u, double complex g, double noise, double complex *out, double *f,
                        double complex *buf)
{
    int best;
    int rc = nearest_at(c, u, g, out, buf, &best);
    if (rc != TRIKE_OK)
        return rc;
    if (fabs(cimag(buf[best])) > noise) {
        *f = cimag(buf[best]) * cimag(buf[best]);
        return TRIKE_OK;
    }
    double gap = INFINITY;
    for (int i = 0; i < c->n; i++)
        if (i != best && fabs(cimag(buf[i])) <= noise)
            gap = fmin(gap, fabs(creal(buf[i]) - creal(buf[best])));
    /* a lone real eigenvalue (its partner not found): the real side all the same */
    *f = isfinite(gap) ? -fmax(0.25 * gap * gap, DBL_MIN) : -1.0;
    return TRIKE_OK;
}

static int add_crit(track *t, int b, trike_critical_kind kind, double u, double complex lam)
{
    if (t->ncrit == t->critcap) { /* as many as there are: no cap */
        int cap = t->critcap ? 2 * t->critcap : 16;
        trike_critical *c = realloc(t->crit, (size_t)cap * sizeof *c);
        if (!c)
            return TRIKE_ENOMEM;
        t->crit = c;
        t->critcap = cap;
    }
    trike_critical *c = &t->crit[t->ncrit++];
    memset(c, 0, sizeof *c);
    c->branch = b;
    c->kind = kind;
    c->speed = u;
    /* where a real pair turns oscillatory (or back) the two eigenvalues are one double real
       one: the imaginary part the solver gives there is its rounding, O(sqrt(eps)) of the
       modulus for a defective pair, not a frequency (it was printed as -30.68 + 1.35e-05i:
       issue 25) */
    c->eigenvalue = kind == TRIKE_CRIT_REAL_TO_COMPLEX || kind == TRIKE_CRIT_COMPLEX_TO_REAL ? creal(lam) : lam;
    return TRIKE_OK;
}

/* the critical speeds between two consecutive tracked points (branch-ordered eigenvalues e0
   at u0, e1 at u1) */
int trike_sweep_criticals(track *t, double u0, const double complex *e0, double u1, const double complex *e1)
{
    ctx *c = t->c;
    const double rtol = t->rtol;
    double complex *buf = t->buf;
    /* The rounding level of the eigenvalues, 64 eps max |lambda| over the two points: a real
       part within it has no sign to speak of (a zero eigenvalue's last bits, the small
       eigenvalues of a model with one of 1e20: a steering damping of 1e20 gave thousands of
       critical speeds at 1e-12 + 0i). A crossing is a change between the branch's sign at its
       last point beyond the level and its sign now, located between those two points: grid
       points that fall within the level (a stiff mode makes it wide) neither make a crossing
       nor hide one (a review's oscillator crossing at 5 m/s under a mode of -1e10 was lost
       on a fine grid when the change was judged an interval at a time). */
    double scale = 0.0;
    for (int b = 0; b < t->n; b++)
        scale = fmax(scale, fmax(cabs(e0[b]), cabs(e1[b])));
    const double noise = TRIKE_SWEEP_NOISE * DBL_EPSILON * scale;
    for (int b = 0; b < t->n; b++) {
        double complex l0 = e0[b], l1 = e1[b];
        int rc = TRIKE_OK;
        if (t->hs[b] == 0 && fabs(creal(l0)) > noise) { /* the branch's first sign */
            t->hs[b] = creal(l0) > 0.0 ? 1 : -1;
            t->hu[b] = u0;
            t->hl[b] = l0;
        }
        /* a real part exactly zero at the interval's end: a crossing there when the branch is
           on the other side just beyond it (a touch is not; an interval that starts at the
           zero never reports, so the point is reported once) */
        if (creal(l1) == 0.0 && creal(l0) != 0.0 && t->hs[b] != 0 && !(cimag(l0) < 0.0 && cimag(l1) < 0.0)) {
            double complex lp;
            const double up = u1 + 1e-3 * (u1 - u0);
            rc = nearest(c, up, l1, &lp, buf);
            if (rc == TRIKE_OK && fabs(creal(lp)) > noise && (creal(lp) > 0.0 ? 1 : -1) != t->hs[b]) {
                rc = add_crit(t, b, t->hs[b] < 0 ? TRIKE_CRIT_DESTABILISING : TRIKE_CRIT_STABILISING, u1, l1);
                t->hs[b] = -t->hs[b];
                t->hu[b] = up;
                t->hl[b] = lp;
            } else if (rc != TRIKE_OK && rc != TRIKE_ENOMEM) {
                rc = TRIKE_OK; /* beyond the model's speeds: nothing to say */
            }
            if (rc != TRIKE_OK)
                return rc;
        }
        /* real part through zero since the last sign (one member of a pair reports) */
        const int s1 = fabs(creal(l1)) > noise ? (creal(l1) > 0.0 ? 1 : -1) : 0;
        if (s1 != 0 && t->hs[b] != 0 && s1 != t->hs[b] && !(cimag(t->hl[b]) < 0.0 && cimag(l1) < 0.0)) {
            double a = t->hu[b], fa = creal(t->hl[b]), bb = u1, fb = creal(l1);
            double complex la = t->hl[b], lb = l1, lm = la;
            const int destab = fa < 0.0;
            int side = 0;
            double um = a;
            for (int it = 0; it < 200; it++) { /* Illinois (regula falsi, Dowell & Jarratt 1971) */
                um = (a * fb - bb * fa) / (fb - fa);
                rc = nearest(c, um, la + (lb - la) * (um - a) / (bb - a + 1e-300), &lm, buf);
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
            rc = add_crit(t, b, destab ? TRIKE_CRIT_DESTABILISING : TRIKE_CRIT_STABILISING, um, lm);
        }
        if (s1 != 0) {
            t->hs[b] = s1;
            t->hu[b] = u1;
            t->hl[b] = l1;
        }
        /* real <-> complex: reported by the member with Im > 0 */
        int r0 = fabs(cimag(l0)) <= noise, r1 = fabs(cimag(l1)) <= noise;
        if (rc == TRIKE_OK && r0 != r1 && (r0 ? cimag(l1) > 0.0 : cimag(l0) > 0.0)) {
            /* Illinois on the pair's discriminant, which is linear in u through the double
               eigenvalue: Im^2 where the pair is complex, -(gap/2)^2 where it is two real ones
               (a 1e-12 bracket took 40 bisections, each an eigenvalue solve) */
            double a = u0, bb = u1, fa = r0 ? -1.0 : 1.0, fb = -fa; /* signs until measured */
            const double complex guess = 0.5 * ((r0 ? l0 : l1) + (r0 ? l1 : l0));
            double complex lm = r0 ? l1 : l0;
            int side = 0, meas_a = 0, meas_b = 0;
            for (int it = 0; it < 200 && fabs(bb - a) > rtol * fmax(fabs(a), fabs(bb)); it++) {
                /* halving until both ends are measured (the grid's ends give only signs), then
                   regula falsi with Illinois' halving of the end that stays */
                double um = meas_a && meas_b ? (a * fb - bb * fa) / (fb - fa) : 0.5 * (a + bb);
                if (!(um > a && um < bb))
                    um = 0.5 * (a + bb);
                double fm;
                rc = discriminant(c, um, guess, noise, &lm, &fm, buf);
                if (rc != TRIKE_OK)
                    return rc;
                if (fm == 0.0) {
                    a = bb = um;
                    break;
                }
                if ((fm < 0.0) == (fa < 0.0)) {
                    a = um;
                    fa = fm;
                    meas_a = 1;
                    if (side == -1 && meas_b)
                        fb *= 0.5;
                    side = -1;
                } else {
                    bb = um;
                    fb = fm;
                    meas_b = 1;
                    if (side == 1 && meas_a)
                        fa *= 0.5;
                    side = 1;
                }
            }
            rc = add_crit(t, b, r0 ? TRIKE_CRIT_REAL_TO_COMPLEX : TRIKE_CRIT_COMPLEX_TO_REAL, 0.5 * (a + bb), lm);
        }
        if (rc != TRIKE_OK)
            return rc;
    }
    return TRIKE_OK;
}

/* labels: each branch named as its mode at the tracked point nearest the nominal speed (the
   middle point without one); the speeds are read in blocks, so a spooled sweep is not loaded */
int trike_sweep_label_branches(ctx *c, const trike_model *model, trike_sweep *out, trike_diag *diag)
{
    const int n = out->n;
    double unom, ub = 0.0, blk[512];
    int has = trike_model_speed(model, &unom);
    int kb = 0, rc = TRIKE_OK;
    for (int k0 = 0; has && rc == TRIKE_OK && k0 < out->npts; k0 += 512) {
        const int m = out->npts - k0 < 512 ? out->npts - k0 : 512;
        rc = trike_sweep_points(out, k0, m, blk, NULL);
        if (k0 == 0 && rc == TRIKE_OK)
            ub = blk[0];
        for (int k = 0; rc == TRIKE_OK && k < m; k++)
            if (fabs(blk[k] - unom) < fabs(ub - unom)) {
                kb = k0 + k;
                ub = blk[k];
            }
    }
    if (!has)
        kb = out->npts / 2;
    double complex *at = malloc((size_t)n * sizeof *at);
    if (rc == TRIKE_OK) rc = at ? trike_sweep_points(out, kb, 1, &ub, at) : TRIKE_ENOMEM;
    const trike_ss *sys;
    if (rc == TRIKE_OK) rc = trike_eval_at(c->ev, ub, &sys, diag);
    if (rc == TRIKE_OK) rc = trike_modal(&sys->A, TRIKE_MODAL_FULL, &c->modes, c->ws);
    trike_label *labels = rc == TRIKE_OK ? calloc((size_t)c->modes.count + 1, sizeof *labels) : NULL;
    if (rc == TRIKE_OK) rc = labels ? trike_model_label_modes(model, ub, &c->modes, labels) : TRIKE_ENOMEM;
    for (int b = 0; rc == TRIKE_OK && b < n; b++) {
        double complex lam = at[b];
        double complex key = cimag(lam) < 0 ? conj(lam) : lam;
        int best = 0;
        for (int m = 1; m < c->modes.count; m++)
            if (cabs(c->modes.mode[m].eigenvalue - key) < cabs(c->modes.mode[best].eigenvalue - key))
                best = m;
        snprintf(out->label[b], sizeof out->label[b], "%s", labels[best]);
    }
    free(labels);
    free(at);
    for (int i = 0; i < out->ncrit; i++)
        snprintf(out->crit[i].label, sizeof out->crit[i].label, "%s", out->label[out->crit[i].branch]);
    return rc;
}

