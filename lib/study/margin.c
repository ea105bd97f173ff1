/* A requirement's margin over a speed window (lib/study/margin.h; theory.md 13.4).
 *
 * On the grid: every mode at every speed (one eigendecomposition a speed), or, for one
 * labelled mode, that mode's branch of the sweep (trike/sweep.h), which carries its label
 * along the speeds. The largest g there is refined: where the grid's maximum is inside the
 * window, to the root of dg/du (Illinois, on the mode followed as the eigenvalue nearest the
 * last), so that G is exact where a grid would be off by O(h^2); at a window end, the end. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "study/margin.h"
#include "trike/sweep.h"

double study_g(const trike_require *req, double complex lam)
{
    return creal(lam) + (req->kind == TRIKE_REQUIRE_STABLE ? 0.0 : req->zeta * cabs(lam));
}

double study_dg(const trike_require *req, double complex lam, double complex dlam)
{
    const double a = cabs(lam);
    return creal(dlam) + (req->kind == TRIKE_REQUIRE_STABLE || a == 0.0 ? 0.0 : req->zeta * creal(conj(lam) * dlam) / a);
}

/* a mode counted by a requirement over all modes: not a structural zero (an integrator's
   eigenvalue, |lambda| at rounding level), which no parameter moves */
static int counted(const trike_mode *m) { return cabs(m->eigenvalue) > m->rounding_level; }

/* the mode nearest lam at (p, u), its g and dg/du */
static int at(study_point *sp, const double *p, const trike_require *req, double u, double complex *lam, double *g,
              double *h, trike_diag *diag)
{
    int rc = study_point_modes(sp, p, u, diag);
    if (rc != TRIKE_OK)
        return rc;
    const int i = study_point_nearest(sp, *lam, NULL);
    *lam = sp->md.mode[i].eigenvalue;
    *g = study_g(req, *lam);
    if (!h)
        return TRIKE_OK;
    double complex dldu;
    rc = study_point_derivs(sp, i, &dldu, NULL, diag);
    *h = study_dg(req, *lam, dldu);
    return rc;
}

/* the maximum of g along the mode through lam at grid speed us[k]: a root of dg/du between
   neighbours, or a window end */
static int refine(study_point *sp, const double *p, const trike_require *req, const double *us, int ns, int k,
                  study_margin *out, trike_diag *diag)
{
    double complex lam = out->lam;
    double g, h;
    int rc = at(sp, p, req, us[k], &lam, &g, &h, diag);
    if (rc != TRIKE_OK)
        return rc;
    out->u = us[k];
    out->G = g;
    out->lam = lam;
    const int far = h > 0 ? k + 1 : k - 1;
    if (h == 0.0 || far < 0 || far >= ns)
        return TRIKE_OK; /* a stationary point, or the window's end */
    double complex lf = lam;
    double gf, hf;
    if ((rc = at(sp, p, req, us[far], &lf, &gf, &hf, diag)) != TRIKE_OK)
        return rc;
    if ((hf > 0) == (h > 0)) { /* no stationary point between: the larger end */
        if (gf > g) {
            out->u = us[far];
            out->G = gf;
            out->lam = lf;
        }
        return TRIKE_OK;
    }
    double a = us[k], b = us[far], ha = h, hb = hf;
    double complex la = lam;
    int side = 0;
    for (int it = 0; it < 60 && fabs(b - a) > 1e-13 * fmax(fabs(a), 1.0); it++) {
        double c = (a * hb - b * ha) / (hb - ha);
        if (!(c > fmin(a, b) && c < fmax(a, b)))
            c = 0.5 * (a + b);
        double complex lc = la;
        double gc, hc;
        if ((rc = at(sp, p, req, c, &lc, &gc, &hc, diag)) != TRIKE_OK)
            return rc;
        if (gc > out->G) {
            out->u = c;
            out->G = gc;
            out->lam = lc;
        }
        if ((hc > 0) == (ha > 0)) {
            a = c, ha = hc, la = lc;
            if (side == -1) hb *= 0.5;
            side = -1;
        } else {
            b = c, hb = hc;
            if (side == 1) ha *= 0.5;
            side = 1;
        }
        if (hc == 0.0)
            break;
    }
    return TRIKE_OK;
}

/* a branch's label names the mode asked for: the same, or with the sweep's qualifiers of one
   mode's branches, " (real)" (real there) and " N" (the N-th of that name) */
static int label_matches(const char *label, const char *mode)
{
    const size_t n = strlen(mode);
    if (strncmp(label, mode, n))
        return 0;
    const char *rest = label + n;
    if (!strncmp(rest, " (real)", 7))
        rest += 7;
    if (*rest == ' ' && rest[1] >= '0' && rest[1] <= '9')
        rest += 1 + strspn(rest + 1, "0123456789");
    return *rest == '\0';
}

/* the grid's largest g: over all counted modes, or over the labelled mode's sweep branches */
static int grid_max(study_point *sp, const double *p, const trike_require *req, const double *us, int ns, int *kbest,
                    study_margin *out, trike_diag *diag)
{
    out->G = -INFINITY;
    *kbest = -1;
    if (req->kind != TRIKE_REQUIRE_ZETA_MODE) {
        for (int k = 0; k < ns; k++) {
            int rc = study_point_modes(sp, p, us[k], diag);
            if (rc != TRIKE_OK)
                return rc;
            for (int i = 0; i < sp->md.count; i++) {
                const double g = study_g(req, sp->md.mode[i].eigenvalue);
                if (counted(&sp->md.mode[i]) && g > out->G) {
                    out->G = g;
                    out->lam = sp->md.mode[i].eigenvalue;
                    *kbest = k;
                }
            }
        }
        return TRIKE_OK;
    }
    int rc = study_point_modes(sp, p, us[0], diag); /* the model at p */
    trike_sweep sw = {0};
    trike_sweep_opts so = {1, 10, 1e-12, 0, NULL, NULL};
    if (rc == TRIKE_OK) rc = trike_sweep_run(sp->cur, us, ns, &so, &sw, diag);
    if (rc != TRIKE_OK)
        return rc;
    sp->neig += sw.npts;
    int found = 0;
    for (int b = 0; b < sw.n; b++) {
        if (!label_matches(sw.label[b], req->mode))
            continue;
        found = 1;
        for (int k = 0, j = 0; k < sw.npts; k++) {
            while (j < ns - 1 && us[j] < sw.speeds[k])
                j++;
            const double complex lam = sw.eig[(size_t)k * sw.n + b];
            const double g = study_g(req, lam);
            if (sw.speeds[k] == us[j] && g > out->G) { /* the grid's own speeds */
                out->G = g;
                out->lam = cimag(lam) < 0 ? conj(lam) : lam;
                *kbest = j;
            }
        }
    }
    trike_sweep_free(&sw);
    if (!found && diag) {
        memset(diag, 0, sizeof *diag);
        snprintf(diag->message, sizeof diag->message, "no mode is labelled '%.47s' over the speeds", req->mode);
    }
    return found ? TRIKE_OK : TRIKE_EINVAL;
}

int study_margin_eval(study_point *sp, const double *p, const trike_require *req, const double *us, int ns,
                      int want_grad, int want_label, study_margin *out, trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    int k;
    int rc = grid_max(sp, p, req, us, ns, &k, out, diag);
    if (rc == TRIKE_OK && k < 0) { /* no mode counted at all */
        out->G = -INFINITY;
        return TRIKE_OK;
    }
    if (rc == TRIKE_OK) rc = refine(sp, p, req, us, ns, k, out, diag);
    /* the final point's modes, for the gradient and the label */
    if (rc == TRIKE_OK) rc = study_point_modes(sp, p, out->u, diag);
    if (rc != TRIKE_OK)
        return rc;
    const int i = study_point_nearest(sp, out->lam, NULL);
    for (int m = 0; m < sp->md.count; m++)
        out->scale = fmax(out->scale, cabs(sp->md.mode[m].eigenvalue));
    if (req->kind == TRIKE_REQUIRE_ZETA_MODE)
        snprintf(out->mode, sizeof out->mode, "%s", req->mode);
    if (want_grad) {
        double complex dldu, dldp[STUDY_MAX_KEYS];
        rc = study_point_derivs(sp, i, &dldu, dldp, diag);
        for (int q = 0; rc == TRIKE_OK && q < sp->nkeys; q++)
            out->grad[q] = study_dg(req, out->lam, dldp[q]);
    }
    if (rc == TRIKE_OK && want_label && req->kind != TRIKE_REQUIRE_ZETA_MODE) {
        trike_label *lab = malloc((size_t)sp->md.count * sizeof *lab);
        rc = lab ? trike_model_label_modes(sp->cur, out->u, &sp->md, lab) : TRIKE_ENOMEM;
        if (rc == TRIKE_OK)
            snprintf(out->mode, sizeof out->mode, "%s", lab[i]);
        free(lab);
    }
    return rc;
}
