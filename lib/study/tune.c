/* Design tolerances (trike/design.h: trike_tune_run; theory.md 13.4).
 *
 * For each parameter with the others nominal, the requirement's margin G(p) (lib/study/margin.c)
 * is negative at the nominal value; stepping outward by steps growing 1.6 times from 1e-3 of the
 * parameter's scale brackets the first value where G >= 0 (or the model's domain, or the range's
 * end), and Brent's method (R. P. Brent, Algorithms for Minimization without Derivatives, 1973,
 * ch. 4) finds the root to rtol. A root of G is where a boundary curve of g = 0 enters the speed
 * window: at a window end, or at a fold inside it (G's maximiser is then a stationary point of
 * g in u); the root is exact to the tolerance, not to a grid of p.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "study/margin.h"
#include "trike/vehicle.h"

int trike_require_parse(const char *text, trike_require *out, char *msg, size_t msgsize)
{
    memset(out, 0, sizeof *out);
    char label[64] = "";
    double z;
    int used = 0;
    if (!strcmp(text, "stable")) {
        out->kind = TRIKE_REQUIRE_STABLE;
        return TRIKE_OK;
    }
    if (sscanf(text, "zeta>=%lf%n", &z, &used) == 1 && text[used] == '\0') {
        out->kind = TRIKE_REQUIRE_ZETA;
    } else if (sscanf(text, "zeta(%63[^)])>=%lf%n", label, &z, &used) == 2 && text[used] == '\0') {
        out->kind = TRIKE_REQUIRE_ZETA_MODE;
        if (strlen(label) >= sizeof out->mode) {
            snprintf(msg, msgsize, "'%.200s': a mode's label has at most %d characters", text, (int)sizeof out->mode - 1);
            return TRIKE_EINVAL;
        }
        memcpy(out->mode, label, strlen(label) + 1);
    } else {
        snprintf(msg, msgsize, "'%.200s': expected stable, zeta>=Z or zeta(MODE)>=Z (e.g. zeta(wobble)>=0.1)", text);
        return TRIKE_EINVAL;
    }
    if (!(z >= 0.0 && z < 1.0)) {
        snprintf(msg, msgsize, "'%.200s': the damping ratio Z must be in [0, 1)", text);
        return TRIKE_EINVAL;
    }
    out->zeta = z;
    return TRIKE_OK;
}

static double *grid(double a, double b, int n)
{
    double *u = malloc((size_t)n * sizeof *u);
    for (int i = 0; u && i < n; i++)
        u[i] = i == n - 1 ? b : a + (b - a) * i / (n - 1);
    return u;
}

int trike_require_margin(const trike_model *model, const trike_require *req, double umin, double umax, int nspeeds,
                         double *margin, double *speed, char *mode, trike_diag *diag)
{
    if (!(umin >= 0.0 && umax > umin) || nspeeds < 2)
        return TRIKE_EINVAL;
    study_point sp;
    double *us = grid(umin, umax, nspeeds);
    int rc = us ? study_point_alloc(&sp, model, NULL, 0) : TRIKE_ENOMEM;
    study_margin m;
    if (rc == TRIKE_OK) {
        rc = study_margin_eval(&sp, NULL, req, us, nspeeds, 0, 1, &m, diag);
        study_point_free(&sp);
    }
    free(us);
    if (rc == TRIKE_OK) {
        *margin = m.G;
        *speed = m.u;
        snprintf(mode, 48, "%s", m.mode);
    }
    return rc;
}

/* the search of one parameter: its study point, the speed grid, the requirement */
typedef struct {
    study_point sp;
    const trike_require *req;
    const double *us;
    int ns;
    double rtol;
    double scale;   /* the parameter's: its range, or its nominal value (a tolerance's floor near 0) */
    double g0;      /* G at the nominal value */
    trike_diag *diag;
} search;

/* G at p: TRIKE_OK, or TRIKE_EMODEL where the model refuses p (outside its domain). Where the
   mode a zeta(MODE) requirement names is not found any more, the requirement cannot hold: G is
   +inf there (the interval ends where the mode is lost) */
static int margin_at(search *s, double p, study_margin *m, int full)
{
    int rc = study_margin_eval(&s->sp, &p, s->req, s->us, s->ns, full, full, m, s->diag);
    if (rc == TRIKE_EINVAL && s->req->kind == TRIKE_REQUIRE_ZETA_MODE) {
        memset(m, 0, sizeof *m);
        m->G = INFINITY;
        m->u = NAN;
        snprintf(m->mode, sizeof m->mode, "%s", s->req->mode);
        m->grad[0] = NAN;
        return TRIKE_OK;
    }
    return rc;
}

/* Brent's root of G between a (G < 0) and b (G >= 0) */
static int brent(search *s, double a, double fa, double b, double fb, double *root)
{
    double c = a, fc = fa, d = b - a, e = d;
    for (int it = 0; it < 200; it++) {
        if ((fb > 0) == (fc > 0)) {
            c = a, fc = fa, d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) {
            a = b, b = c, c = a;
            fa = fb, fb = fc, fc = fa;
        }
        const double tol = s->rtol * fmax(fabs(b), 1e-12 * s->scale), m = 0.5 * (c - b); /* a root at 0 too */
        if (fabs(m) <= tol || fb == 0.0)
            break;
        if (fabs(e) >= tol && fabs(fa) > fabs(fb)) { /* interpolation: secant or inverse quadratic */
            double pp, q, r, t = fb / fa;
            if (a == c) {
                pp = 2.0 * m * t;
                q = 1.0 - t;
            } else {
                q = fa / fc, r = fb / fc;
                pp = t * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0));
                q = (q - 1.0) * (r - 1.0) * (t - 1.0);
            }
            if (pp > 0) q = -q; else pp = -pp;
            if (2.0 * pp < fmin(3.0 * m * q - fabs(tol * q), fabs(e * q))) {
                e = d;
                d = pp / q;
            } else {
                d = m, e = m;
            }
        } else {
            d = m, e = m;
        }
        a = b, fa = fb;
        b += fabs(d) > tol ? d : (m > 0 ? tol : -tol);
        study_margin mm;
        int rc = margin_at(s, b, &mm, 0);
        if (rc != TRIKE_OK)
            return rc;
        fb = mm.G;
    }
    /* b and c bracket the root within the tolerance: b when it is the root, else the one where
       the requirement holds (G < 0) */
    *root = fb <= 0 ? b : c;
    return TRIKE_OK;
}

/* the parameter's value is one the model accepts (built, with its states): no eigenvalues */
static int valid_at(search *s, double p)
{
    trike_model *m = NULL;
    trike_diag d;
    int rc = trike_model_with_param(s->sp.base, s->sp.key[0], p, &m, &d);
    if (rc == TRIKE_OK && trike_model_nstates(m) != s->sp.n)
        rc = TRIKE_EMODEL;
    trike_eval *ev = NULL;
    const trike_mat *A;
    if (rc == TRIKE_OK && (rc = trike_eval_alloc(m, &ev)) == TRIKE_OK) /* a singular mass matrix, say */
        rc = trike_eval_state_matrix(ev, s->us[0], &A, &d) == TRIKE_OK ? TRIKE_OK : TRIKE_EMODEL;
    trike_eval_free(ev);
    trike_model_free(m);
    return rc;
}

/* the edge of the model's domain between ok (accepted) and bad (refused), to rtol; 0 itself
   where the domain ends at 0 (a damping >= 0, a relaxation length > 0: 6.6e-63 was printed) */
static int domain_edge(search *s, double ok, double bad, double scale, double *edge, double *probe)
{
    if (ok * bad <= 0.0 && valid_at(s, -ok * 1e-12) != TRIKE_OK) {
        /* the edge is 0, within 1e-12 of the scale: itself accepted (a damping of 0) or not (a
           mass of 0), the requirement then checked at the nearest value kept */
        *edge = *probe = 0.0;
        if (valid_at(s, 0.0) != TRIKE_OK)
            *probe = ok > 0 ? 1e-12 * scale : -1e-12 * scale;
        if (valid_at(s, *probe) == TRIKE_OK)
            return TRIKE_OK;
    }
    for (int it = 0; it < 200 && fabs(bad - ok) > s->rtol * fmax(fabs(ok), 1e-12 * scale); it++) {
        const double mid = 0.5 * (ok + bad);
        const int rc = valid_at(s, mid);
        if (rc == TRIKE_OK)
            ok = mid;
        else if (rc == TRIKE_EMODEL)
            bad = mid;
        else
            return rc;
    }
    *edge = *probe = ok;
    return TRIKE_OK;
}

/* one side (dir -1 below, +1 above) of the interval of a parameter with nominal value p0 */
static int search_side(search *s, const trike_design_param *par, double p0, int dir, trike_tune_side *out)
{
    memset(out, 0, sizeof *out);
    out->value = NAN;
    out->speed = NAN;
    out->margin_slope = NAN;
    const double scale = par->has_range ? par->hi - par->lo : (p0 != 0.0 ? fabs(p0) : 1.0);
    const double limit = par->has_range ? (dir < 0 ? par->lo : par->hi) : p0 + dir * 1e4 * fmax(fabs(p0), 1.0);
    s->scale = scale;
    double prev = p0, fprev = s->g0, step = 1e-3 * scale, root = NAN;
    study_margin m;
    int rc = TRIKE_OK;
    for (int it = 0; it < 400 && rc == TRIKE_OK && prev != limit; it++, step *= 1.6) {
        double q = p0 + dir * step;
        if ((dir < 0 && q < limit) || (dir > 0 && q > limit))
            q = limit;
        rc = margin_at(s, q, &m, 0);
        if (rc == TRIKE_ESINGULAR)
            rc = TRIKE_EMODEL; /* a singular mass matrix there: the domain's edge too */
        if (rc == TRIKE_EMODEL) { /* past the domain's edge: the edge, unless G rises to 0 before it */
            double edge, probe;
            if ((rc = domain_edge(s, prev, q, scale, &edge, &probe)) != TRIKE_OK)
                return rc;
            if ((rc = margin_at(s, probe, &m, 0)) != TRIKE_OK)
                return rc;
            if (m.G < 0) {
                out->value = edge;
                out->limit = TRIKE_TUNE_DOMAIN;
                return TRIKE_OK;
            }
            q = probe;
        }
        if (rc == TRIKE_OK && m.G >= 0) {
            if ((rc = brent(s, prev, fprev, q, m.G, &root)) != TRIKE_OK)
                return rc;
            if ((rc = margin_at(s, root, &m, 1)) != TRIKE_OK)
                return rc;
            /* a root within the tolerance's floor of 0 is 0 (G jumps where a mass passes 0) */
            out->value = fabs(root) <= 2e-12 * scale ? 0.0 : root;
            out->limit = TRIKE_TUNE_SPEC;
            out->speed = m.u;
            snprintf(out->mode, sizeof out->mode, "%s", m.mode);
            out->margin_slope = m.grad[0];
            out->eigenvalue = m.lam;
            return TRIKE_OK;
        }
        prev = q;
        fprev = m.G;
    }
    return rc; /* the requirement holds up to the limit: unbounded there */
}

/* d(extreme)/d(p_k): -(dg/dp_k) / (dg/dp_i) at the extreme (key i at its extreme, the others
   nominal), at the speed and eigenvalue that limit it */
static int extreme_sens(const trike_model *model, const trike_require *req, const trike_design_param *params,
                        int np, int i, const double *nominal, const trike_tune_side *ex, double *sens,
                        trike_diag *diag)
{
    for (int k = 0; k < np; k++) {
        sens[k] = k == i ? 1.0 : NAN;
        if (k == i || ex->limit != TRIKE_TUNE_SPEC)
            continue;
        const char *keys[2] = {params[i].key, params[k].key};
        const double p[2] = {ex->value, nominal[k]};
        study_point sp;
        int rc = study_point_alloc(&sp, model, keys, 2);
        if (rc == TRIKE_OK) rc = study_point_modes(&sp, p, ex->speed, diag);
        if (rc == TRIKE_OK) {
            /* the limiting eigenvalue: the one the root's margin found (the named mode's for
               zeta(MODE), never an integrator's) */
            const int best = study_point_nearest(&sp, ex->eigenvalue, NULL);
            double complex dldu, dldp[2];
            rc = study_point_derivs(&sp, best, &dldu, dldp, diag);
            if (rc == TRIKE_OK) {
                const double complex lam = sp.md.mode[best].eigenvalue;
                const double gi = study_dg(req, lam, dldp[0]), gk = study_dg(req, lam, dldp[1]);
                if (gi != 0.0)
                    sens[k] = -gk / gi;
            }
        }
        study_point_free(&sp);
        if (rc != TRIKE_OK)
            return rc;
    }
    return TRIKE_OK;
}

static int check_args(const trike_model *model, const trike_require *req, const trike_design_param *params, int np,
                      const trike_tune_opts *opts)
{
    if (!model || !req || !params || !opts || np < 1 || np > TRIKE_DESIGN_MAX_PARAMS)
        return TRIKE_EINVAL;
    if (!(opts->umin >= 0.0 && opts->umax > opts->umin && isfinite(opts->umax)) || opts->nspeeds < 0 ||
        opts->nspeeds == 1 || opts->rtol < 0 || opts->minimize >= np || opts->maximize >= np ||
        (opts->minimize >= 0 && opts->maximize >= 0))
        return TRIKE_EINVAL;
    for (int k = 0; k < np; k++)
        if (!params[k].key[0] || (params[k].has_range && !(params[k].lo < params[k].hi)))
            return TRIKE_EINVAL;
    return TRIKE_OK;
}

int trike_tune_run(const trike_model *model, const trike_require *req, const trike_design_param *params, int np,
                   const trike_tune_opts *opts, trike_tune *out, trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    if (diag)
        memset(diag, 0, sizeof *diag);
    int rc = check_args(model, req, params, np, opts);
    if (rc != TRIKE_OK)
        return rc;
    const int ns = opts->nspeeds ? opts->nspeeds : 100;
    double *us = grid(opts->umin, opts->umax, ns), nominal[TRIKE_DESIGN_MAX_PARAMS];
    if (!us)
        return TRIKE_ENOMEM;
    out->req = *req;
    out->umin = opts->umin;
    out->umax = opts->umax;
    out->nparams = np;
    out->extreme_param = -1;
    snprintf(out->model_name, sizeof out->model_name, "%s", trike_model_name(model));
    rc = trike_require_margin(model, req, opts->umin, opts->umax, ns, &out->nominal_margin, &out->nominal_speed,
                              out->nominal_mode, diag);
    for (int k = 0; rc == TRIKE_OK && k < np; k++) {
        trike_tune_interval *iv = &out->interval[k];
        snprintf(iv->key, sizeof iv->key, "%s", params[k].key);
        snprintf(out->unit[k], sizeof out->unit[k], "%s", trike_param_unit(model, params[k].key));
        rc = trike_model_param_get(model, params[k].key, &iv->nominal, diag);
        nominal[k] = iv->nominal;
        if (rc == TRIKE_OK && params[k].has_range && !(iv->nominal >= params[k].lo && iv->nominal <= params[k].hi)) {
            rc = TRIKE_EINVAL;
            if (diag)
                snprintf(diag->message, sizeof diag->message, "%.100s: the nominal value %.17g is outside the range",
                         params[k].key, iv->nominal);
        }
    }
    /* the intervals: only where the nominal model meets the requirement */
    for (int k = 0; rc == TRIKE_OK && out->nominal_margin < 0 && k < np; k++) {
        search s = {.req = req, .us = us, .ns = ns, .rtol = opts->rtol > 0 ? opts->rtol : 1e-12,
                    .g0 = out->nominal_margin, .diag = diag};
        const char *key = params[k].key;
        rc = study_point_alloc(&s.sp, model, &key, 1);
        for (int dir = 0; rc == TRIKE_OK && dir < 2; dir++)
            rc = search_side(&s, &params[k], out->interval[k].nominal, dir ? 1 : -1, &out->interval[k].side[dir]);
        out->neig += s.sp.neig;
        study_point_free(&s.sp);
    }
    const int ex = opts->minimize >= 0 ? opts->minimize : opts->maximize;
    if (rc == TRIKE_OK && out->nominal_margin < 0 && ex >= 0) {
        out->has_extreme = 1;
        out->extreme_param = ex;
        out->extreme = out->interval[ex].side[opts->minimize >= 0 ? 0 : 1];
        rc = extreme_sens(model, req, params, np, ex, nominal, &out->extreme, out->extreme_sens, diag);
    }
    free(us);
    return rc;
}
