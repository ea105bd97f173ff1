/* kind: three_wheeler (theory.md section 8).
 *
 * One linear model with all the vehicle's modes, derived from Newton-Euler in ISO 8855 axes
 * (x forward, y left, z up; roll phi positive right side down; yaw rate r positive left):
 *   handling  m (v' + u r) - m_s h phi'' = sum F_yi
 *             I_z r' = sum x_i F_yi + M_z
 *             I_x phi'' - m_s h (v' + u r) = m_s g h phi - K_phi phi - C_phi phi'
 *                                           + H (delta' cos(eps) + r) + sum y_i F_si
 *   tyres     F_yi = C_ai alpha_i + C_gi gamma_i,  alpha_i = delta_wi - (v + x_i r) / u,
 *             gamma_i = kappa_i phi + gamma_ci + gamma_input_i;  for steered wheels with a
 *             relaxation length sigma: (sigma / u) F_yi' + F_yi = C_ai alpha_i + C_gi gamma_i
 *   steering  I_f delta'' + c_f delta' = -t_n sum F_yf + F_zf t_n sin(eps) delta
 *                                      - H cos(eps) phi' + k_c (delta_h - delta)
 *             I_h delta_h'' = -k_c (delta_h - delta) - k_r delta_h - c_r delta_h' + T_steer
 *             (a rigid column: delta_h = delta, one inertia I_f + I_h); delta_wi = delta cos(eps)
 *   ride      m_s z'' = sum F_si,  I_y theta'' = -sum x_i F_si,  m_ui z_ui'' = -F_si - k_ti (z_ui - r_i)
 *             F_si = -k_i D_i - c_i D_i',  D_i = z + y_i phi - x_i theta - z_ui
 *   camber    tau gamma_c' + gamma_c = k_ay a_y + k_phi phi + k_r r,  a_y = v' + u r
 * with H = I_w u / R_w the front wheel's spin momentum. Written as E x' = A(u) x + B(u) w with
 * E constant and A, B polynomials in u of degree -1..1, so the general state_space machinery
 * (E^-1 applied once per power at set-up) evaluates it at any speed without allocation.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/model_impl.h"
#include "linalg/solve.h"

#define G_ACC 9.80665
#define MAXW 6

typedef struct wheel {
    char name[32];
    double x, y, ca, cg, kappa;
    int steered, cambered, has_susp;
    double k, c, mu_, kt;
} wheel;

typedef struct tw {
    double m, ms, iz, ix, iy, h, hcg, kphi, cphi;
    int nw;
    wheel w[MAXW];
    int steering, flex, relax;
    double If, cf, eps, trail, sigma, kc, Ih, kr, cr, Iw, Rw;
    int control;
    double kay, kroll, kyaw, tau;
    double fz[MAXW];
} tw;

static int num_key(trike_yaml *y, struct fy_node *map, const char *key, const char *what,
                   const char *unit, int sign, int required, double dflt, double *out)
{
    struct fy_node *v = trike_yaml_get(map, key, NULL);
    char full[96];
    snprintf(full, sizeof full, "%s%s%s", what, what[0] ? "." : "", key);
    if (!v) {
        if (required)
            return trike_yaml_fail(y, map, TRIKE_EMODEL, "missing key '%s' (%s)", full, unit);
        *out = dflt;
        return TRIKE_OK;
    }
    int rc = trike_yaml_number(y, v, full, out);
    if (rc != TRIKE_OK)
        return rc;
    if ((sign > 0 && !(*out > 0.0)) || (sign == 0 && !(*out >= 0.0)))
        return trike_yaml_fail(y, v, TRIKE_EMODEL, "%s must be %s (%s), got %g", full,
                               sign > 0 ? "> 0" : ">= 0", unit, *out);
    return TRIKE_OK;
}

static int bool_key(trike_yaml *y, struct fy_node *map, const char *key, const char *what, int *out)
{
    struct fy_node *v = trike_yaml_get(map, key, NULL);
    *out = 0;
    if (!v)
        return TRIKE_OK;
    char buf[16];
    int rc = trike_yaml_string(y, v, key, buf, sizeof buf);
    if (rc != TRIKE_OK)
        return rc;
    if (!strcmp(buf, "true") || !strcmp(buf, "yes"))
        *out = 1;
    else if (strcmp(buf, "false") && strcmp(buf, "no"))
        return trike_yaml_fail(y, v, TRIKE_EMODEL, "%s.%s must be true or false", what, key);
    return TRIKE_OK;
}

static int read_wheels(trike_yaml *y, tw *t)
{
    struct fy_node *ws = trike_yaml_get(y->root, "wheels", NULL);
    if (!ws)
        return trike_yaml_fail(y, y->root, TRIKE_EMODEL, "missing key 'wheels' (a list of three wheels)");
    if (fy_node_get_type(ws) != FYNT_SEQUENCE)
        return trike_yaml_fail(y, ws, TRIKE_EMODEL, "wheels must be a list of wheels");
    t->nw = fy_node_sequence_item_count(ws);
    if (t->nw != 3)
        return trike_yaml_fail(y, ws, TRIKE_EMODEL, "a three_wheeler has 3 wheels, the list has %d", t->nw);
    static const char *const wkeys[] = {"name", "x", "y", "cornering_stiffness", "camber_stiffness",
                                        "roll_camber", "steered", "cambered", "suspension", NULL};
    static const char *const skeys[] = {"stiffness", "damping", "unsprung_mass", "tyre_stiffness", NULL};
    int nsusp = 0, rc = TRIKE_OK;
    for (int i = 0; i < t->nw && rc == TRIKE_OK; i++) {
        struct fy_node *wn = fy_node_sequence_get_by_index(ws, i);
        wheel *w = &t->w[i];
        char what[48];
        snprintf(what, sizeof what, "wheels[%d]", i + 1);
        rc = trike_yaml_check_keys(y, wn, wkeys, what);
        struct fy_node *nm = rc == TRIKE_OK ? trike_yaml_get(wn, "name", NULL) : NULL;
        if (rc == TRIKE_OK && !nm)
            rc = trike_yaml_fail(y, wn, TRIKE_EMODEL, "%s: missing key 'name'", what);
        if (rc == TRIKE_OK) rc = trike_yaml_string(y, nm, "wheel name", w->name, sizeof w->name);
        for (int q = 0; rc == TRIKE_OK && q < i; q++)
            if (!strcmp(t->w[q].name, w->name))
                rc = trike_yaml_fail(y, nm, TRIKE_EMODEL, "two wheels are named '%s'", w->name);
        if (rc == TRIKE_OK) snprintf(what, sizeof what, "wheels.%s", w->name);
        if (rc == TRIKE_OK) rc = num_key(y, wn, "x", what, "m, ahead of the CG", -1, 1, 0, &w->x);
        if (rc == TRIKE_OK) rc = num_key(y, wn, "y", what, "m, left of the CG", -1, 1, 0, &w->y);
        if (rc == TRIKE_OK) rc = num_key(y, wn, "cornering_stiffness", what, "N/rad", 1, 1, 0, &w->ca);
        if (rc == TRIKE_OK) rc = num_key(y, wn, "camber_stiffness", what, "N/rad", 0, 0, 0, &w->cg);
        if (rc == TRIKE_OK) rc = num_key(y, wn, "roll_camber", what, "rad/rad", -1, 0, 0, &w->kappa);
        if (rc == TRIKE_OK) rc = bool_key(y, wn, "steered", what, &w->steered);
        if (rc == TRIKE_OK) rc = bool_key(y, wn, "cambered", what, &w->cambered);
        struct fy_node *sn = rc == TRIKE_OK ? trike_yaml_get(wn, "suspension", NULL) : NULL;
        if (sn) {
            char sw[64];
            snprintf(sw, sizeof sw, "%s.suspension", what);
            w->has_susp = 1;
            nsusp++;
            rc = trike_yaml_check_keys(y, sn, skeys, sw);
            if (rc == TRIKE_OK) rc = num_key(y, sn, "stiffness", sw, "N/m", 1, 1, 0, &w->k);
            if (rc == TRIKE_OK) rc = num_key(y, sn, "damping", sw, "N s/m", 0, 1, 0, &w->c);
            if (rc == TRIKE_OK) rc = num_key(y, sn, "unsprung_mass", sw, "kg", 1, 1, 0, &w->mu_);
            if (rc == TRIKE_OK) rc = num_key(y, sn, "tyre_stiffness", sw, "N/m", 1, 1, 0, &w->kt);
        }
    }
    if (rc == TRIKE_OK && nsusp != 0 && nsusp != t->nw)
        rc = trike_yaml_fail(y, ws, TRIKE_EMODEL, "give a suspension for every wheel or for none (%d of %d have one)",
                             nsusp, t->nw);
    return rc;
}

/* static wheel loads: sum F = m g, sum x F = 0, sum y F = 0 (CG at the origin) */
static int static_loads(trike_yaml *y, tw *t)
{
    double a[3][4];
    for (int i = 0; i < 3; i++) {
        a[0][i] = 1.0;
        a[1][i] = t->w[i].x;
        a[2][i] = t->w[i].y;
    }
    a[0][3] = t->m * G_ACC;
    a[1][3] = a[2][3] = 0.0;
    /* Cramer's rule on the 3x3 system */
    double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                 a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                 a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    double scale = fabs(t->w[0].x - t->w[1].x) + fabs(t->w[0].x - t->w[2].x) + fabs(t->w[0].y - t->w[1].y) +
                   fabs(t->w[0].y - t->w[2].y);
    if (!(fabs(det) > 1e-9 * scale * scale))
        return trike_yaml_fail(y, trike_yaml_get(y->root, "wheels", NULL), TRIKE_EMODEL,
                               "the wheels are in one line: they cannot carry the vehicle");
    for (int i = 0; i < 3; i++) {
        double m3[3][3];
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                m3[r][c] = c == i ? a[r][3] : a[r][c];
        double di = m3[0][0] * (m3[1][1] * m3[2][2] - m3[1][2] * m3[2][1]) -
                    m3[0][1] * (m3[1][0] * m3[2][2] - m3[1][2] * m3[2][0]) +
                    m3[0][2] * (m3[1][0] * m3[2][1] - m3[1][1] * m3[2][0]);
        t->fz[i] = di / det;
        if (!(t->fz[i] > 0.0))
            return trike_yaml_fail(y, trike_yaml_get(y->root, "wheels", NULL), TRIKE_EMODEL,
                                   "the CG (the origin) is outside the triangle of the wheels: wheel '%s' "
                                   "would carry %.4g N",
                                   t->w[i].name, t->fz[i]);
    }
    return TRIKE_OK;
}

static int read_params(trike_yaml *y, tw *t)
{
    static const char *const keys[] = {"format", "kind", "name", "description", "speed", "mass",
                                       "sprung_mass", "yaw_inertia", "roll_inertia", "pitch_inertia",
                                       "cg_height", "roll_arm", "roll_stiffness", "roll_damping",
                                       "wheels", "steering", "camber_control", NULL};
    struct fy_node *R = y->root;
    int rc = trike_yaml_check_keys(y, R, keys, "a three_wheeler model");
    if (rc == TRIKE_OK) rc = num_key(y, R, "mass", "", "kg", 1, 1, 0, &t->m);
    if (rc == TRIKE_OK) rc = num_key(y, R, "yaw_inertia", "", "kg m^2", 1, 1, 0, &t->iz);
    if (rc == TRIKE_OK) rc = num_key(y, R, "roll_inertia", "", "kg m^2, sprung mass about its CG", 1, 1, 0, &t->ix);
    if (rc == TRIKE_OK) rc = num_key(y, R, "cg_height", "", "m", 1, 1, 0, &t->hcg);
    if (rc == TRIKE_OK) rc = num_key(y, R, "roll_arm", "", "m, sprung CG above the roll axis", 0, 1, 0, &t->h);
    if (rc == TRIKE_OK) rc = read_wheels(y, t);
    if (rc != TRIKE_OK)
        return rc;
    int susp = t->w[0].has_susp;
    double mu_sum = 0.0;
    for (int i = 0; i < t->nw; i++)
        mu_sum += susp ? t->w[i].mu_ : 0.0;
    rc = num_key(y, R, "sprung_mass", "", "kg", 1, 0, t->m - mu_sum, &t->ms);
    if (rc == TRIKE_OK && !(t->ms > 0.0 && t->ms <= t->m))
        rc = trike_yaml_fail(y, trike_yaml_get(R, "sprung_mass", NULL) ? trike_yaml_get(R, "sprung_mass", NULL) : R,
                             TRIKE_EMODEL, "sprung_mass must be in (0, mass], got %g kg", t->ms);
    if (rc == TRIKE_OK && susp && fabs(t->ms + mu_sum - t->m) > 1e-9 * t->m)
        rc = trike_yaml_fail(y, R, TRIKE_EMODEL, "mass (%g kg) must equal sprung_mass + the unsprung masses (%g kg)",
                             t->m, t->ms + mu_sum);
    if (rc == TRIKE_OK) rc = num_key(y, R, "pitch_inertia", "", "kg m^2", 1, susp, 0, &t->iy);
    if (rc == TRIKE_OK) rc = num_key(y, R, "roll_stiffness", "", "N m/rad", 0, !susp, 0, &t->kphi);
    if (rc == TRIKE_OK) rc = num_key(y, R, "roll_damping", "", "N m s/rad", 0, 0, 0, &t->cphi);
    if (rc == TRIKE_OK) rc = static_loads(y, t);
    struct fy_node *st = rc == TRIKE_OK ? trike_yaml_get(R, "steering", NULL) : NULL;
    if (st) {
        static const char *const sk[] = {"inertia", "damping", "caster", "trail", "relaxation_length",
                                         "column_stiffness", "handlebar_inertia", "rider_stiffness",
                                         "rider_damping", "wheel_spin_inertia", "wheel_radius", NULL};
        t->steering = 1;
        rc = trike_yaml_check_keys(y, st, sk, "steering");
        if (rc == TRIKE_OK) rc = num_key(y, st, "inertia", "steering", "kg m^2 about the steering axis", 1, 1, 0, &t->If);
        if (rc == TRIKE_OK) rc = num_key(y, st, "damping", "steering", "N m s/rad", 0, 0, 0, &t->cf);
        if (rc == TRIKE_OK) rc = num_key(y, st, "caster", "steering", "rad", 0, 0, 0, &t->eps);
        if (rc == TRIKE_OK) rc = num_key(y, st, "trail", "steering", "m", -1, 1, 0, &t->trail);
        if (rc == TRIKE_OK) rc = num_key(y, st, "relaxation_length", "steering", "m", 0, 0, 0, &t->sigma);
        if (rc == TRIKE_OK) rc = num_key(y, st, "column_stiffness", "steering", "N m/rad", 0, 0, 0, &t->kc);
        if (rc == TRIKE_OK) rc = num_key(y, st, "handlebar_inertia", "steering", "kg m^2", 0, 0, 0, &t->Ih);
        if (rc == TRIKE_OK) rc = num_key(y, st, "rider_stiffness", "steering", "N m/rad", 0, 0, 0, &t->kr);
        if (rc == TRIKE_OK) rc = num_key(y, st, "rider_damping", "steering", "N m s/rad", 0, 0, 0, &t->cr);
        if (rc == TRIKE_OK) rc = num_key(y, st, "wheel_spin_inertia", "steering", "kg m^2", 0, 0, 0, &t->Iw);
        if (rc == TRIKE_OK) rc = num_key(y, st, "wheel_radius", "steering", "m", 1, t->Iw > 0, 1.0, &t->Rw);
        if (rc == TRIKE_OK && !(t->eps < 1.2))
            rc = trike_yaml_fail(y, trike_yaml_get(st, "caster", NULL), TRIKE_EMODEL,
                                 "steering.caster is in radians and must be below 1.2 (69 deg), got %g", t->eps);
        t->flex = t->kc > 0.0;
        if (rc == TRIKE_OK && t->flex && !(t->Ih > 0.0))
            rc = trike_yaml_fail(y, st, TRIKE_EMODEL, "steering.handlebar_inertia must be > 0 with a column_stiffness");
        t->relax = t->sigma > 0.0;
        int ns = 0;
        for (int i = 0; i < t->nw; i++)
            ns += t->w[i].steered;
        if (rc == TRIKE_OK && ns == 0)
            rc = trike_yaml_fail(y, st, TRIKE_EMODEL, "a steering section needs a wheel with steered: true");
    }
    struct fy_node *cc = rc == TRIKE_OK ? trike_yaml_get(R, "camber_control", NULL) : NULL;
    if (cc) {
        static const char *const ck[] = {"gain_lateral_acc", "gain_roll", "gain_yaw_rate", "time_constant", NULL};
        t->control = 1;
        rc = trike_yaml_check_keys(y, cc, ck, "camber_control");
        if (rc == TRIKE_OK) rc = num_key(y, cc, "gain_lateral_acc", "camber_control", "rad per m/s^2", -1, 0, 0, &t->kay);
        if (rc == TRIKE_OK) rc = num_key(y, cc, "gain_roll", "camber_control", "rad/rad", -1, 0, 0, &t->kroll);
        if (rc == TRIKE_OK) rc = num_key(y, cc, "gain_yaw_rate", "camber_control", "rad per rad/s", -1, 0, 0, &t->kyaw);
        if (rc == TRIKE_OK) rc = num_key(y, cc, "time_constant", "camber_control", "s", 1, 1, 0, &t->tau);
        int nc = 0;
        for (int i = 0; i < t->nw; i++)
            nc += t->w[i].cambered;
        if (rc == TRIKE_OK && nc == 0)
            rc = trike_yaml_fail(y, cc, TRIKE_EMODEL, "camber_control needs a wheel with cambered: true");
    }
    return rc;
}

/* ---- assembly ---------------------------------------------------------------------------- */

typedef struct sys {
    int n, m, p;
    /* E (n x n), A_p and B_p (p = -1, 0, 1), C_p, D_p: dense row-major scratch */
    double *E, *A[3], *B[3], *C[3], *D[3];
} sys_t;

#define AE(i, j) s->E[(size_t)(i) * s->n + (j)]
#define AA(p, i, j) s->A[(p) + 1][(size_t)(i) * s->n + (j)]
#define AB(p, i, j) s->B[(p) + 1][(size_t)(i) * s->m + (j)]
#define AC(p, i, j) s->C[(p) + 1][(size_t)(i) * s->n + (j)]
#define AD(p, i, j) s->D[(p) + 1][(size_t)(i) * s->m + (j)]

static int add_name(trike_names *nm, int *k, const char *fmt, const char *arg)
{
    char buf[64];
    snprintf(buf, sizeof buf, fmt, arg);
    return trike_names_set(nm, (*k)++, buf);
}

int trike_vehicle_read_three_wheeler(trike_yaml *y, trike_model *md)
{
    tw t;
    memset(&t, 0, sizeof t);
    int rc = read_params(y, &t);
    if (rc != TRIKE_OK)
        return rc;
    const int susp = t.w[0].has_susp, nw = t.nw;
    /* state layout */
    int n = 0;
    const int iv = n++, ir = n++, iphi = n++, iphid = n++;
    int idl = -1, idld = -1, idh = -1, idhd = -1, iz = -1, ith = -1, izd = -1, ithd = -1, igc = -1;
    int iF[MAXW], izu[MAXW], izud[MAXW];
    if (t.steering) {
        idl = n++;
        idld = n++;
        if (t.flex) {
            idh = n++;
            idhd = n++;
        }
    }
    for (int i = 0; i < nw; i++)
        iF[i] = t.steering && t.relax && t.w[i].steered ? n++ : -1;
    if (susp) {
        iz = n++;
        ith = n++;
        izd = n++;
        ithd = n++;
        for (int i = 0; i < nw; i++)
            izu[i] = n++;
        for (int i = 0; i < nw; i++)
            izud[i] = n++;
    }
    if (t.control)
        igc = n++;
    /* inputs */
    int m = 0, iMz, iT = -1, ist[MAXW], icb[MAXW], irv[MAXW];
    for (int i = 0; i < nw; i++)
        ist[i] = !t.steering && t.w[i].steered ? m++ : -1;
    if (t.steering)
        iT = m++;
    for (int i = 0; i < nw; i++)
        icb[i] = t.w[i].cambered ? m++ : -1;
    iMz = m++;
    for (int i = 0; i < nw; i++)
        irv[i] = susp ? m++ : -1;
    /* outputs */
    int p = 0;
    const int ov = p++, orr = p++, ophi = p++, oay = p++, obeta = p++;
    int odl = t.steering ? p++ : -1, odh = t.flex ? p++ : -1;
    int oz = susp ? p++ : -1, oth = susp ? p++ : -1, ozacc = susp ? p++ : -1;
    int otr[MAXW], otf[MAXW];
    for (int i = 0; i < nw; i++) {
        otr[i] = susp ? p++ : -1;
        otf[i] = susp ? p++ : -1;
    }
    int ogc = t.control ? p++ : -1;

    sys_t S = {n, m, p, NULL, {0}, {0}, {0}, {0}}, *s = &S;
    S.E = calloc((size_t)n * n, sizeof(double));
    int ok = S.E != NULL;
    for (int q = 0; q < 3; q++) {
        S.A[q] = calloc((size_t)n * n, sizeof(double));
        S.B[q] = calloc((size_t)n * m, sizeof(double));
        S.C[q] = calloc((size_t)p * n, sizeof(double));
        S.D[q] = calloc((size_t)p * m, sizeof(double));
        ok = ok && S.A[q] && S.B[q] && S.C[q] && S.D[q];
    }
    if (!ok) {
        rc = trike_yaml_fail(y, NULL, TRIKE_ENOMEM, "out of memory");
        goto done;
    }
    const double ce = cos(t.eps), tn = t.trail * ce; /* normal trail */
    const double Hu = t.steering && t.Iw > 0.0 ? t.Iw / t.Rw : 0.0; /* spin momentum per unit speed */
    double fzf = 0.0;
    for (int i = 0; i < nw; i++)
        if (t.w[i].steered)
            fzf += t.fz[i];
    for (int i = 0; i < n; i++)
        AE(i, i) = 1.0;
    /* kinematic rows */
    AA(0, iphi, iphid) = 1.0;
    if (t.steering) {
        AA(0, idl, idld) = 1.0;
        if (t.flex)
            AA(0, idh, idhd) = 1.0;
    }
    /* lateral and yaw */
    AE(iv, iv) = t.m;
    AE(iv, iphid) = -t.ms * t.h;
    AA(1, iv, ir) = -t.m * 1.0; /* -m u r */
    AE(ir, ir) = t.iz;
    AB(0, ir, iMz) = 1.0;
    /* roll about the roll axis */
    AE(iphid, iphid) = t.ix + t.ms * t.h * t.h;
    AE(iphid, iv) = -t.ms * t.h;
    AA(0, iphid, iphi) = t.ms * G_ACC * t.h - t.kphi;
    AA(0, iphid, iphid) = -t.cphi;
    AA(1, iphid, ir) = t.ms * t.h + Hu; /* m_s h u r + H r */
    if (t.steering)
        AA(1, iphid, idld) = Hu * ce;
    /* tyre forces: static ones enter the v, r (and steering) rows directly */
    for (int i = 0; i < nw; i++) {
        const wheel *w = &t.w[i];
        /* coefficient rows of F_i = sum_p u^p (c_p . x + d_p . w) */
        double fv[3] = {0}, fr[3] = {0}, fphi[3] = {0}, fdl[3] = {0}, fgc[3] = {0};
        double fst[3] = {0}, fcb[3] = {0};
        fv[0] = -w->ca;        /* u^-1 */
        fr[0] = -w->ca * w->x; /* u^-1 */
        fphi[1] = w->cg * w->kappa;
        if (w->steered && t.steering)
            fdl[1] = w->ca * ce;
        if (w->steered && !t.steering)
            fst[1] = w->ca;
        if (w->cambered) {
            fcb[1] = w->cg;
            if (t.control)
                fgc[1] = w->cg;
        }
        int rows[3] = {iv, ir, t.steering && w->steered ? idld : -1};
        double fac[3] = {1.0, w->x, -tn};
        if (iF[i] >= 0) {
            /* sigma F' = u (C alpha + C_g gamma) - u F: the static coefficients shifted by one power */
            const int f = iF[i];
            AE(f, f) = t.sigma;
            AA(1, f, f) = -1.0;
            for (int q = 0; q < 2; q++) {
                AA(q, f, iv) += fv[q];
                AA(q, f, ir) += fr[q];
                AA(q, f, iphi) += fphi[q];
                if (idl >= 0) AA(q, f, idl) += fdl[q];
                if (igc >= 0) AA(q, f, igc) += fgc[q];
                if (icb[i] >= 0) AB(q, f, icb[i]) += fcb[q];
            }
            for (int k = 0; k < 3; k++)
                if (rows[k] >= 0)
                    AA(0, rows[k], f) += fac[k];
        } else {
            for (int k = 0; k < 3; k++) {
                if (rows[k] < 0)
                    continue;
                for (int q = -1; q <= 1; q++) {
                    AA(q, rows[k], iv) += fac[k] * fv[q + 1];
                    AA(q, rows[k], ir) += fac[k] * fr[q + 1];
                    AA(q, rows[k], iphi) += fac[k] * fphi[q + 1];
                    if (idl >= 0) AA(q, rows[k], idl) += fac[k] * fdl[q + 1];
                    if (igc >= 0) AA(q, rows[k], igc) += fac[k] * fgc[q + 1];
                    if (ist[i] >= 0) AB(q, rows[k], ist[i]) += fac[k] * fst[q + 1];
                    if (icb[i] >= 0) AB(q, rows[k], icb[i]) += fac[k] * fcb[q + 1];
                }
            }
        }
    }
    /* steering assembly */
    if (t.steering) {
        AE(idld, idld) = t.If + (t.flex ? 0.0 : t.Ih);
        AA(0, idld, idld) += -t.cf;
        AA(0, idld, idl) += fzf * tn * sin(t.eps);
        AA(1, idld, iphid) += -Hu * ce;
        if (t.flex) {
            AA(0, idld, idl) += -t.kc;
            AA(0, idld, idh) += t.kc;
            AE(idhd, idhd) = t.Ih;
            AA(0, idhd, idh) = -t.kc - t.kr;
            AA(0, idhd, idl) = t.kc;
            AA(0, idhd, idhd) = -t.cr;
            AB(0, idhd, iT) = 1.0;
        } else {
            AA(0, idld, idl) += -t.kr;
            AA(0, idld, idld) += -t.cr;
            AB(0, idld, iT) = 1.0;
        }
    }
    /* ride: F_si = -k_i D_i - c_i D_i', D_i = z + y_i phi - x_i theta - z_ui */
    if (susp) {
        AA(0, iz, izd) = 1.0;
        AA(0, ith, ithd) = 1.0;
        AE(izd, izd) = t.ms;
        AE(ithd, ithd) = t.iy;
        for (int i = 0; i < nw; i++) {
            const wheel *w = &t.w[i];
            AA(0, izu[i], izud[i]) = 1.0;
            AE(izud[i], izud[i]) = w->mu_;
            const int pos[4] = {iz, iphi, ith, izu[i]}, vel[4] = {izd, iphid, ithd, izud[i]};
            const double g[4] = {1.0, w->y, -w->x, -1.0};
            /* rows receiving F_si with factor: heave 1, pitch -x_i, roll y_i, wheel -1 */
            const int rows[4] = {izd, ithd, iphid, izud[i]};
            const double f[4] = {1.0, -w->x, w->y, -1.0};
            for (int r = 0; r < 4; r++)
                for (int c = 0; c < 4; c++) {
                    AA(0, rows[r], pos[c]) += -f[r] * w->k * g[c];
                    AA(0, rows[r], vel[c]) += -f[r] * w->c * g[c];
                }
            AA(0, izud[i], izu[i]) += -w->kt;
            AB(0, izud[i], irv[i]) = w->kt;
        }
    }
    /* outputs that are states */
    AC(0, ov, iv) = 1.0;
    AC(0, orr, ir) = 1.0;
    AC(0, ophi, iphi) = 1.0;
    AC(-1, obeta, iv) = 1.0; /* v / u */
    if (odl >= 0) AC(0, odl, idl) = 1.0;
    if (odh >= 0) AC(0, odh, idh) = 1.0;
    if (susp) {
        AC(0, oz, iz) = 1.0;
        AC(0, oth, ith) = 1.0;
        for (int i = 0; i < nw; i++) {
            const wheel *w = &t.w[i];
            AC(0, otr[i], iz) = 1.0;
            AC(0, otr[i], iphi) = w->y;
            AC(0, otr[i], ith) = -w->x;
            AC(0, otr[i], izu[i]) = -1.0;
            AC(0, otf[i], izu[i]) = -w->kt;
            AD(0, otf[i], irv[i]) = w->kt;
        }
    }
    if (ogc >= 0) AC(0, ogc, igc) = 1.0;
    /* rows of E^-1 [A_p B_p] for the accelerations (lateral, heave) and the camber law */
    {
        trike_lsolver ls;
        rc = trike_lsolve_alloc(&ls, n, 3 * (n + m));
        if (rc != TRIKE_OK) {
            rc = trike_yaml_fail(y, NULL, rc, "out of memory");
            goto done;
        }
        trike_mat Em, blk[6];
        const trike_mat *rhs[6];
        trike_mat_alloc(&Em, n, n);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                TRIKE_MAT_AT(Em, i, j) = AE(i, j);
        for (int q = 0; q < 3; q++) {
            trike_mat_alloc(&blk[2 * q], n, n);
            trike_mat_alloc(&blk[2 * q + 1], n, m);
            for (int i = 0; i < n; i++) {
                for (int j = 0; j < n; j++)
                    TRIKE_MAT_AT(blk[2 * q], i, j) = s->A[q][(size_t)i * n + j];
                for (int j = 0; j < m; j++)
                    TRIKE_MAT_AT(blk[2 * q + 1], i, j) = s->B[q][(size_t)i * m + j];
            }
            rhs[2 * q] = &blk[2 * q];
            rhs[2 * q + 1] = &blk[2 * q + 1];
        }
        double rcond;
        rc = trike_lsolve(&ls, &Em, rhs, 6, TRIKE_SOS_RCOND_MIN, &rcond);
        if (rc != TRIKE_OK) {
            rc = trike_yaml_fail(y, y->root, TRIKE_EMODEL,
                                 "the vehicle's mass matrix is singular (reciprocal condition number %.3g): "
                                 "check the masses and inertias", rcond);
        } else {
            /* X = E^-1 [A_-1 B_-1 A_0 B_0 A_1 B_1]; v' = row iv of X, z'' = row izd */
            const double *X = ls.x;
#define XA(q, i, j) X[(size_t)(i) + (size_t)((q) * (n + m) + (j)) * n]
#define XB(q, i, j) X[(size_t)(i) + (size_t)((q) * (n + m) + n + (j)) * n]
            for (int q = 0; q < 3; q++) {
                for (int j = 0; j < n; j++) {
                    AC(q - 1, oay, j) += XA(q, iv, j);
                    if (susp) AC(q - 1, ozacc, j) += XA(q, izd, j);
                    if (t.control) AA(q - 1, igc, j) += t.kay * XA(q, iv, j);
                }
                for (int j = 0; j < m; j++) {
                    AD(q - 1, oay, j) += XB(q, iv, j);
                    if (susp) AD(q - 1, ozacc, j) += XB(q, izd, j);
                    if (t.control) AB(q - 1, igc, j) += t.kay * XB(q, iv, j);
                }
            }
#undef XA
#undef XB
            AC(1, oay, ir) += 1.0; /* + u r */
            if (t.control) {
                AE(igc, igc) = t.tau;
                AA(1, igc, ir) += t.kay;
                AA(0, igc, iphi) += t.kroll;
                AA(0, igc, ir) += t.kyaw;
                AA(0, igc, igc) += -1.0;
            }
        }
        trike_mat_free(&Em);
        for (int q = 0; q < 6; q++)
            trike_mat_free(&blk[q]);
        trike_lsolve_free(&ls);
        if (rc != TRIKE_OK)
            goto done;
    }
    /* into the model: E (power 0), A, B, C, D with powers -1..1 where non-zero */
    md->n = n;
    md->m = m;
    md->p = p;
    md->nmat = 5;
    static const char *const mn[5] = {"A", "B", "C", "D", "E"};
    const int rows5[5] = {n, n, p, p, n}, cols5[5] = {n, m, n, m, n};
    for (int k = 0; k < 5 && rc == TRIKE_OK; k++) {
        md->matname[k] = mn[k];
        md->present[k] = 1;
        md->mat[k].rows = rows5[k];
        md->mat[k].cols = cols5[k];
        for (int q = -1; k < 4 && q <= 1 && rc == TRIKE_OK; q++) {
            const double *src = k == 0 ? s->A[q + 1] : k == 1 ? s->B[q + 1] : k == 2 ? s->C[q + 1] : s->D[q + 1];
            int nz = 0;
            for (int i = 0; i < rows5[k] * cols5[k]; i++)
                nz |= src[i] != 0.0;
            if (!nz && !(q == 0))
                continue;
            trike_mat *T;
            rc = trike_spmat_term(&md->mat[k], q, &T);
            for (int i = 0; rc == TRIKE_OK && i < rows5[k]; i++)
                for (int j = 0; j < cols5[k]; j++)
                    TRIKE_MAT_AT(*T, i, j) = src[(size_t)i * cols5[k] + j];
        }
        if (k == 4 && rc == TRIKE_OK) {
            trike_mat *T;
            rc = trike_spmat_term(&md->mat[4], 0, &T);
            for (int i = 0; rc == TRIKE_OK && i < n; i++)
                for (int j = 0; j < n; j++)
                    TRIKE_MAT_AT(*T, i, j) = AE(i, j);
        }
    }
    /* names: states, inputs, outputs; coordinates = states; labels per state */
    if (rc == TRIKE_OK) rc = trike_names_alloc(&md->states, n, "x");
    if (rc == TRIKE_OK) rc = trike_names_alloc(&md->labels, n, "x");
    if (rc == TRIKE_OK) rc = trike_names_alloc(&md->inputs, m, "w");
    if (rc == TRIKE_OK) rc = trike_names_alloc(&md->outputs, p, "y");
    if (rc == TRIKE_OK) {
        const char *sn[64] = {0}, *ln[64] = {0};
        char dyn[64][48], dynl[64][48];
        sn[iv] = "lateral_velocity"; ln[iv] = "yaw/sideslip";
        sn[ir] = "yaw_rate";         ln[ir] = "yaw/sideslip";
        sn[iphi] = "roll";           ln[iphi] = "roll";
        sn[iphid] = "d_roll";        ln[iphid] = "roll";
        if (idl >= 0) { sn[idl] = "steer"; ln[idl] = "wobble"; sn[idld] = "d_steer"; ln[idld] = "wobble"; }
        if (idh >= 0) { sn[idh] = "handlebar"; ln[idh] = "wobble"; sn[idhd] = "d_handlebar"; ln[idhd] = "wobble"; }
        if (susp) {
            sn[iz] = "heave"; ln[iz] = "bounce"; sn[izd] = "d_heave"; ln[izd] = "bounce";
            sn[ith] = "pitch"; ln[ith] = "pitch"; sn[ithd] = "d_pitch"; ln[ithd] = "pitch";
        }
        for (int i = 0; i < nw; i++) {
            if (iF[i] >= 0) {
                snprintf(dyn[iF[i]], 48, "tyre_force_y_%s", t.w[i].name);
                snprintf(dynl[iF[i]], 48, "tyre lag %s", t.w[i].name);
                sn[iF[i]] = dyn[iF[i]];
                ln[iF[i]] = dynl[iF[i]];
            }
            if (susp) {
                snprintf(dyn[izu[i]], 48, "wheel_%s", t.w[i].name);
                snprintf(dynl[izu[i]], 48, "wheel hop %s", t.w[i].name);
                snprintf(dyn[izud[i]], 48, "d_wheel_%s", t.w[i].name);
                snprintf(dynl[izud[i]], 48, "wheel hop %s", t.w[i].name);
                sn[izu[i]] = dyn[izu[i]];
                ln[izu[i]] = dynl[izu[i]];
                sn[izud[i]] = dyn[izud[i]];
                ln[izud[i]] = dynl[izud[i]];
            }
        }
        if (igc >= 0) { sn[igc] = "camber_actuator"; ln[igc] = "camber actuator"; }
        for (int i = 0; rc == TRIKE_OK && i < n; i++) {
            rc = trike_names_set(&md->states, i, sn[i]);
            if (rc == TRIKE_OK) rc = trike_names_set(&md->labels, i, ln[i]);
        }
        int k = 0;
        for (int i = 0; rc == TRIKE_OK && i < nw; i++)
            if (ist[i] >= 0) rc = add_name(&md->inputs, &k, "steer_%s", t.w[i].name);
        if (rc == TRIKE_OK && iT >= 0) rc = add_name(&md->inputs, &k, "%s", "T_steer");
        for (int i = 0; rc == TRIKE_OK && i < nw; i++)
            if (icb[i] >= 0) rc = add_name(&md->inputs, &k, "camber_%s", t.w[i].name);
        if (rc == TRIKE_OK) rc = add_name(&md->inputs, &k, "%s", "Mz");
        for (int i = 0; rc == TRIKE_OK && i < nw; i++)
            if (irv[i] >= 0) rc = add_name(&md->inputs, &k, "road_%s", t.w[i].name);
        k = 0;
        const char *fixed[5] = {"lateral_velocity", "yaw_rate", "roll", "lateral_acc", "sideslip"};
        for (int i = 0; rc == TRIKE_OK && i < 5; i++)
            rc = add_name(&md->outputs, &k, "%s", fixed[i]);
        if (rc == TRIKE_OK && odl >= 0) rc = add_name(&md->outputs, &k, "%s", "steer");
        if (rc == TRIKE_OK && odh >= 0) rc = add_name(&md->outputs, &k, "%s", "handlebar");
        if (rc == TRIKE_OK && susp) {
            rc = add_name(&md->outputs, &k, "%s", "heave");
            if (rc == TRIKE_OK) rc = add_name(&md->outputs, &k, "%s", "pitch");
            if (rc == TRIKE_OK) rc = add_name(&md->outputs, &k, "%s", "body_acc");
            for (int i = 0; rc == TRIKE_OK && i < nw; i++) {
                rc = add_name(&md->outputs, &k, "travel_%s", t.w[i].name);
                if (rc == TRIKE_OK) rc = add_name(&md->outputs, &k, "tyre_force_%s", t.w[i].name);
            }
        }
        if (rc == TRIKE_OK && ogc >= 0) rc = add_name(&md->outputs, &k, "%s", "camber");
    }
    if (rc == TRIKE_OK) rc = trike_names_copy(&md->states, &md->coords);
    /* label weights: amplitudes made comparable as angles (rad): sideslip v/u, yaw angle
       r/|lambda|, roll, steer, pitch; lengths over the wheelbase; tyre forces over C_alpha
       (a slip angle); rates of coordinates do not vote */
    if (rc == TRIKE_OK && n <= 64) {
        double L = t.w[0].x, ca0 = 1.0;
        for (int i = 0; i < nw; i++) {
            L = fmax(L, fabs(t.w[i].x));
            if (t.w[i].steered)
                ca0 = t.w[i].ca;
        }
        L = fmax(L, 0.5);
        md->has_label_weights = 1;
        md->label_weight[iv] = 1.0 / fmax(md->speed, 1.0);
        md->label_weight[ir] = 1.0;
        md->label_by_angle[ir] = 1;
        md->label_weight[iphi] = 1.0;
        if (idl >= 0) md->label_weight[idl] = 1.0;
        if (idh >= 0) md->label_weight[idh] = 1.0;
        if (susp) {
            md->label_weight[iz] = 1.0 / L;
            md->label_weight[ith] = 1.0;
            for (int i = 0; i < nw; i++)
                md->label_weight[izu[i]] = 1.0 / L;
        }
        for (int i = 0; i < nw; i++)
            if (iF[i] >= 0)
                md->label_weight[iF[i]] = 0.25 / ca0; /* a lag state votes weakly */
        if (igc >= 0) md->label_weight[igc] = 0.25; /* the actuator follows the vehicle */
    }
    if (rc != TRIKE_OK && rc != TRIKE_EMODEL)
        rc = trike_yaml_fail(y, NULL, rc, "out of memory");
    md->nq = n;
    /* wheel names and distances behind the front-most wheel (ride: road delays) */
    {
        double xf = t.w[0].x;
        for (int i = 0; i < nw; i++)
            xf = fmax(xf, t.w[i].x);
        md->nwheels = nw;
        for (int i = 0; i < nw; i++) {
            snprintf(md->wheel_name[i], sizeof md->wheel_name[i], "%s", t.w[i].name);
            md->wheel_behind[i] = xf - t.w[i].x;
        }
    }
    /* parameters for info and limits */
    if (rc == TRIKE_OK) {
        double L, T, ls;
        trike_three_wheeler_geometry(t.w[0].x, t.w[0].y, t.w[1].x, t.w[1].y, t.w[2].x, t.w[2].y, &L, &T, &ls);
        double cf = 0, cr = 0, xf = 0, xr = 0;
        for (int i = 0; i < nw; i++) {
            if (t.w[i].x > 0) { cf += t.w[i].ca; xf += t.w[i].ca * t.w[i].x; }
            else { cr += t.w[i].ca; xr += t.w[i].ca * t.w[i].x; }
        }
        static const char *const pn[] = {"mass [kg]", "sprung_mass [kg]", "cg_height [m]", "roll_arm [m]",
                                         "wheelbase [m]", "track [m]", "cg_from_single_axle [m]",
                                         "front_cornering_stiffness [N/rad]", "rear_cornering_stiffness [N/rad]",
                                         "front_axle_x [m]", "rear_axle_x [m]", "roll_stiffness_extra [N m/rad]",
                                         "front_load [N]"};
        const double pv[] = {t.m, t.ms, t.hcg, t.h, L, T, ls, cf, cr, cf > 0 ? xf / cf : 0, cr > 0 ? xr / cr : 0,
                             t.kphi, fzf};
        md->nparams = 13;
        for (int i = 0; i < 13; i++) {
            md->param_name[i] = pn[i];
            md->params[i] = pv[i];
        }
    }
done:
    free(S.E);
    for (int q = 0; q < 3; q++) {
        free(S.A[q]);
        free(S.B[q]);
        free(S.C[q]);
        free(S.D[q]);
    }
    return rc;
}

void trike_three_wheeler_geometry(double x0, double y0, double x1, double y1, double x2, double y2,
                                  double *wheelbase, double *track, double *single_to_cg)
{
    /* the single wheel is the one whose x differs from the other two (the pair share an axle) */
    double xs[3] = {x0, x1, x2}, ys[3] = {y0, y1, y2};
    int single = 0;
    double best = -1.0;
    for (int i = 0; i < 3; i++) {
        int a = (i + 1) % 3, b = (i + 2) % 3;
        double d = fabs(xs[a] - xs[b]); /* the pair should have equal x */
        double score = -d + fabs(xs[i] - 0.5 * (xs[a] + xs[b]));
        if (score > best) {
            best = score;
            single = i;
        }
    }
    int a = (single + 1) % 3, b = (single + 2) % 3;
    double xpair = 0.5 * (xs[a] + xs[b]);
    *wheelbase = fabs(xs[single] - xpair);
    *track = fabs(ys[a] - ys[b]);
    *single_to_cg = fabs(xs[single]); /* the CG is the origin */
}
