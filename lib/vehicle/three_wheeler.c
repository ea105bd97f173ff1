/* kind: three_wheeler, built from typed parameters (trike/vehicle.h; theory.md section 8).
 *
 * One linear model with all the vehicle's modes, derived from Newton-Euler in ISO 8855 axes
 * (x forward, y left, z up; roll phi positive right side down; yaw rate r positive left). With
 * I_s the steering inertia on the axis (I_f + I_h for a rigid column), c = cos(eps),
 * s = sin(eps), t_n = t c the normal trail, H = I_w u / R_w the steered wheel's spin momentum:
 *   lateral   m (v' + u r) - m_s h_r phi'' = sum F_yi                                    (8.1)
 *   yaw       I_z r' + c I_s delta'' = sum (x_i - t_p,i) F_yi + M_z - H (phi' - s delta')   (8.2)
 *   roll      I_O phi'' - m_s h_r (v' + u r) - s I_s delta''
 *               = m_s g h_r phi - K_phi phi - C_phi phi' + H (r + c delta') + sum y_i F_si  (8.3)
 *   steer     I_s (delta'' + c r' - s phi'') = -c_s delta' - k_r delta - (t_n + c t_p) F_yf
 *               + F_zf t_n s delta + F_zf t_n gamma_f - H (c phi' + s r) + T_steer          (8.4)
 *   tyres     alpha_i = c delta - (v + x_i r - t_n delta') / u  (steered; else delta_i - ...)
 *             (sigma / u) F_yi' + F_yi = C_ai alpha_i + C_gi gamma_i,
 *             gamma_i = kappa_i phi + gamma_c + gamma_input_i                            (8.6)
 *   column    (k_c > 0) the fork and the handlebar each obey (8.4)'s inertia terms on the
 *             same axis, joined by k_c (delta_h - delta); the rider acts on delta_h      (8.5)
 *   ride      m_s z'' = sum F_si,  I_y theta'' = -sum x_i F_si,
 *             m_ui z_ui'' = -F_si - k_ti (z_ui - r_i),  F_si = -k_i D_i - c_i D_i',
 *             D_i = z + y_i phi - x_i theta - z_ui                                       (8.7)
 *   camber    tau gamma_c' + gamma_c = k_ay a_y + k_phi phi + k_r r,  a_y = v' + u r      (8.8)
 *   loads     dFz_i = k_ti (r_i - z_ui) + S^-1_{i,3} M,  S = [1; x; y] of the wheels,
 *             M = -K_phi phi - C_phi phi' - (m h - m_s h_r) a_y + m_s h_r h_a phi''      (8.9)
 * Written as E x' = A(u) x + B(u) w with E constant and A, B, C, D polynomials in u of degree
 * -1..1, so the general state_space machinery (E^-1 applied once per power at set-up)
 * evaluates it at any speed without allocation.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "linalg/consts.h"
#include "linalg/solve.h"
#include "trike/vehicle.h"
#include "vehicle/kind.h"


void trike_three_wheeler_init(trike_three_wheeler *p)
{
    memset(p, 0, sizeof *p);
    p->speed = -1.0;
}

/* ---- validation -------------------------------------------------------------------------- */

typedef struct ctx {
    trike_model *md; /* errors name their key in md (trike_model_set_err_key), warnings go to md */
    trike_diag *diag;
} ctx;

static int fail(ctx *c, const char *key, int status, const char *fmt, ...)
{
    trike_model_set_err_key(c->md, key);
    if (c->diag) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(c->diag->message, sizeof c->diag->message, fmt, ap);
        va_end(ap);
    }
    return status;
}

static void warn(ctx *c, const char *key, const char *fmt, ...)
{
    trike_diag *d = trike_model_add_warning(c->md, key);
    if (!d)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(d->message, sizeof d->message, fmt, ap);
    va_end(ap);
}

/* sign: 1 (> 0), 0 (>= 0), -1 (any finite) */
static int check(ctx *c, const char *prefix, const char *key, double v, int sign, const char *unit)
{
    char full[96];
    snprintf(full, sizeof full, "%s%s", prefix, key);
    if (!isfinite(v))
        return fail(c, full, TRIKE_EMODEL, "%s must be a finite number (%s)", full, unit);
    if ((sign > 0 && !(v > 0.0)) || (sign == 0 && !(v >= 0.0)))
        return fail(c, full, TRIKE_EMODEL, "%s must be %s (%s), got %g", full, sign > 0 ? "> 0" : ">= 0", unit, v);
    return TRIKE_OK;
}

/* a length far beyond the plausible (metres given in millimetres?) */
static void plausible_length(ctx *c, const char *key, double v, double limit)
{
    if (fabs(v) > limit)
        warn(c, key, "%s = %g m is implausible for a three-wheeler (above %g m): %g m, given in mm?", key, v,
             limit, v / 1000.0);
}

static double det3(const double a[3][3])
{
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

/* S^-1 for S = [1 1 1; x_1 x_2 x_3; y_1 y_2 y_3] (the wheel loads carrying a vertical force,
 * a pitch moment and a roll moment), by cofactors; det its determinant */
static void inverse3(const double S[3][3], double inv[3][3], double *det)
{
    *det = det3(S);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
            inv[i][j] = (S[r0][c0] * S[r1][c1] - S[r0][c1] * S[r1][c0]) / *det;
        }
}

static int validate_wheel(ctx *c, const trike_three_wheeler *p, int i)
{
    const trike_tw_wheel *w = &p->wheel[i];
    char pre[64];
    if (!w->name[0]) {
        snprintf(pre, sizeof pre, "wheels[%d]", i + 1);
        return fail(c, pre, TRIKE_EMODEL, "%s: missing key 'name'", pre);
    }
    for (int q = 0; q < i; q++)
        if (!strcmp(p->wheel[q].name, w->name)) {
            snprintf(pre, sizeof pre, "wheels.%s.name", w->name);
            return fail(c, pre, TRIKE_EMODEL, "two wheels are named '%s'", w->name);
        }
    snprintf(pre, sizeof pre, "wheels.%s.", w->name);
    int rc = check(c, pre, "x", w->x, -1, "m, ahead of the CG");
    if (rc == TRIKE_OK) rc = check(c, pre, "y", w->y, -1, "m, left of the CG");
    if (rc == TRIKE_OK) rc = check(c, pre, "cornering_stiffness", w->cornering_stiffness, 1, "N/rad");
    if (rc == TRIKE_OK) rc = check(c, pre, "camber_stiffness", w->camber_stiffness, 0, "N/rad");
    if (rc == TRIKE_OK) rc = check(c, pre, "roll_camber", w->roll_camber, -1, "rad/rad");
    if (rc == TRIKE_OK) rc = check(c, pre, "radius", w->radius, 0, "m, wheel centre height");
    if (rc == TRIKE_OK && w->has_suspension) {
        char sp[80];
        snprintf(sp, sizeof sp, "%ssuspension.", pre);
        rc = check(c, sp, "stiffness", w->suspension.stiffness, 1, "N/m");
        if (rc == TRIKE_OK) rc = check(c, sp, "damping", w->suspension.damping, 0, "N s/m");
        if (rc == TRIKE_OK) rc = check(c, sp, "unsprung_mass", w->suspension.unsprung_mass, 1, "kg");
        if (rc == TRIKE_OK) rc = check(c, sp, "tyre_stiffness", w->suspension.tyre_stiffness, 1, "N/m");
    }
    if (rc == TRIKE_OK && w->has_suspension != p->wheel[0].has_suspension)
        rc = fail(c, "wheels", TRIKE_EMODEL, "give a suspension for every wheel or for none");
    if (rc == TRIKE_OK) {
        char key[80];
        snprintf(key, sizeof key, "%sradius", pre);
        plausible_length(c, key, w->radius, 2.0);
    }
    return rc;
}

static void wheel_geometry(const trike_three_wheeler *p, trike_tw_geometry *g)
{
    /* the single wheel is the one whose x differs from the other two (the pair share an axle) */
    int single = 0;
    double best = -INFINITY;
    for (int i = 0; i < 3; i++) {
        int a = (i + 1) % 3, b = (i + 2) % 3;
        double score = -fabs(p->wheel[a].x - p->wheel[b].x) +
                       fabs(p->wheel[i].x - 0.5 * (p->wheel[a].x + p->wheel[b].x));
        if (score > best) {
            best = score;
            single = i;
        }
    }
    int a = (single + 1) % 3, b = (single + 2) % 3;
    g->single = single;
    g->wheelbase = fabs(p->wheel[single].x - 0.5 * (p->wheel[a].x + p->wheel[b].x));
    g->track = fabs(p->wheel[a].y - p->wheel[b].y);
    g->cg_to_single = fabs(p->wheel[single].x);
}

static int validate(ctx *c, const trike_three_wheeler *p, trike_tw_geometry *g, double Sinv[3][3])
{
    int rc = check(c, "", "mass", p->mass, 1, "kg");
    if (rc == TRIKE_OK) rc = check(c, "", "yaw_inertia", p->yaw_inertia, 1, "kg m^2");
    if (rc == TRIKE_OK) rc = check(c, "", "roll_inertia", p->roll_inertia, 1, "kg m^2, sprung mass about its CG");
    if (rc == TRIKE_OK) rc = check(c, "", "cg_height", p->cg_height, 1, "m");
    if (rc == TRIKE_OK) rc = check(c, "", "roll_arm", p->roll_arm, 0, "m, sprung CG above the roll axis");
    if (rc == TRIKE_OK) rc = check(c, "", "roll_stiffness", p->roll_stiffness, 0, "N m/rad");
    if (rc == TRIKE_OK) rc = check(c, "", "roll_damping", p->roll_damping, 0, "N m s/rad");
    if (rc == TRIKE_OK) rc = check(c, "", "pitch_inertia", p->pitch_inertia, 0, "kg m^2");
    if (rc == TRIKE_OK && p->roll_arm >= p->cg_height)
        rc = fail(c, "roll_arm", TRIKE_EMODEL,
                  "roll_arm (%g m) must be below cg_height (%g m): the roll axis would be under the ground",
                  p->roll_arm, p->cg_height);
    for (int i = 0; rc == TRIKE_OK && i < 3; i++)
        rc = validate_wheel(c, p, i);
    if (rc != TRIKE_OK)
        return rc;
    const int susp = p->wheel[0].has_suspension;
    double mu = 0.0, mur = 0.0;
    for (int i = 0; i < 3; i++)
        if (susp) {
            mu += p->wheel[i].suspension.unsprung_mass;
            mur += p->wheel[i].suspension.unsprung_mass * p->wheel[i].radius;
        }
    const double ms = p->sprung_mass > 0.0 ? p->sprung_mass : p->mass - mu;
    if (!(ms > 0.0 && ms <= p->mass) || !isfinite(p->sprung_mass))
        return fail(c, p->sprung_mass > 0.0 ? "sprung_mass" : "mass", TRIKE_EMODEL,
                    "sprung_mass must be in (0, mass], got %g kg", ms);
    if (susp && fabs(ms + mu - p->mass) > 1e-9 * p->mass)
        return fail(c, "mass", TRIKE_EMODEL, "mass (%g kg) must equal sprung_mass + the unsprung masses (%g kg)",
                    p->mass, ms + mu);
    if (susp && !(p->pitch_inertia > 0.0))
        return fail(c, "pitch_inertia", TRIKE_EMODEL, "missing key 'pitch_inertia' (kg m^2, > 0 with suspensions)");
    if (!susp && !(p->roll_stiffness > 0.0))
        return fail(c, "roll_stiffness", TRIKE_EMODEL,
                    "missing key 'roll_stiffness' (N m/rad, > 0 without suspensions)");
    if (!susp && ms < p->mass) {
        /* the non-rolling mass sits at the wheels' mean centre height */
        double rbar = (p->wheel[0].radius + p->wheel[1].radius + p->wheel[2].radius) / 3.0;
        mur = (p->mass - ms) * rbar;
    }
    g->sprung_mass = ms;
    g->sprung_cg_height = (p->mass * p->cg_height - mur) / ms;
    g->roll_axis_height = g->sprung_cg_height - p->roll_arm;
    if (!(g->roll_axis_height >= 0.0))
        return fail(c, "roll_arm", TRIKE_EMODEL,
                    "roll_arm (%g m) puts the roll axis under the ground: the sprung CG is %.4g m high", p->roll_arm,
                    g->sprung_cg_height);
    /* statics: sum F = m g, sum x F = 0, sum y F = 0 (the CG at the origin) */
    double S[3][3], det;
    for (int i = 0; i < 3; i++) {
        S[0][i] = 1.0;
        S[1][i] = p->wheel[i].x;
        S[2][i] = p->wheel[i].y;
    }
    double scale = fabs(S[1][0] - S[1][1]) + fabs(S[1][0] - S[1][2]) + fabs(S[2][0] - S[2][1]) + fabs(S[2][0] - S[2][2]);
    inverse3(S, Sinv, &det);
    if (!(fabs(det) > 1e-9 * scale * scale))
        return fail(c, "wheels", TRIKE_EMODEL, "the wheels are in one line: they cannot carry the vehicle");
    for (int i = 0; i < 3; i++) {
        g->static_load[i] = Sinv[i][0] * p->mass * TRIKE_G_ACC;
        if (!(g->static_load[i] > 0.0))
            return fail(c, "wheels", TRIKE_EMODEL,
                        "the CG (the origin) is outside the triangle of the wheels: wheel '%s' would carry %.4g N",
                        p->wheel[i].name, g->static_load[i]);
    }
    wheel_geometry(p, g);
    plausible_length(c, "wheels", g->wheelbase, 10.0);
    plausible_length(c, "cg_height", p->cg_height, 3.0);
    int nsteer = 0, ncamb = 0;
    for (int i = 0; i < 3; i++) {
        nsteer += p->wheel[i].steered;
        ncamb += p->wheel[i].cambered;
    }
    const trike_tw_steering *st = &p->steering;
    if (st->present) {
        rc = check(c, "steering.", "inertia", st->inertia, 1, "kg m^2 about the steering axis");
        if (rc == TRIKE_OK) rc = check(c, "steering.", "damping", st->damping, 0, "N m s/rad");
        if (rc == TRIKE_OK) rc = check(c, "steering.", "caster", st->caster, 0, "rad");
        if (rc == TRIKE_OK) rc = check(c, "steering.", "trail", st->trail, -1, "m");
        if (rc == TRIKE_OK) rc = check(c, "steering.", "pneumatic_trail", st->pneumatic_trail, 0, "m");
        if (rc == TRIKE_OK) rc = check(c, "steering.", "relaxation_length", st->relaxation_length, 0, "m");
        if (rc == TRIKE_OK) rc = check(c, "steering.", "column_stiffness", st->column_stiffness, 0, "N m/rad");
        if (rc == TRIKE_OK) rc = check(c, "steering.", "handlebar_inertia", st->handlebar_inertia, 0, "kg m^2");
        if (rc == TRIKE_OK) rc = check(c, "steering.", "rider_stiffness", st->rider_stiffness, 0, "N m/rad");
        if (rc == TRIKE_OK) rc = check(c, "steering.", "rider_damping", st->rider_damping, 0, "N m s/rad");
        if (rc == TRIKE_OK) rc = check(c, "steering.", "wheel_spin_inertia", st->wheel_spin_inertia, 0, "kg m^2");
        if (rc == TRIKE_OK) rc = check(c, "steering.", "wheel_radius", st->wheel_radius, 0, "m");
        if (rc == TRIKE_OK && !(st->caster < 1.2))
            rc = fail(c, "steering.caster", TRIKE_EMODEL,
                      "steering.caster is in radians and must be below 1.2 (69 deg), got %g", st->caster);
        if (rc == TRIKE_OK && st->column_stiffness > 0.0 && !(st->handlebar_inertia > 0.0))
            rc = fail(c, "steering.handlebar_inertia", TRIKE_EMODEL,
                      "steering.handlebar_inertia must be > 0 with a column_stiffness");
        if (rc == TRIKE_OK && nsteer == 0)
            rc = fail(c, "steering", TRIKE_EMODEL, "a steering section needs a wheel with steered: true");
        if (rc == TRIKE_OK && st->wheel_spin_inertia > 0.0 && !(st->wheel_radius > 0.0)) {
            int has_r = 0;
            for (int i = 0; i < 3; i++)
                has_r |= p->wheel[i].steered && p->wheel[i].radius > 0.0;
            if (!has_r)
                rc = fail(c, "steering.wheel_radius", TRIKE_EMODEL,
                          "steering.wheel_radius (m, > 0) is needed with a wheel_spin_inertia");
        }
        if (rc != TRIKE_OK)
            return rc;
        plausible_length(c, "steering.trail", st->trail, 0.5);
        plausible_length(c, "steering.pneumatic_trail", st->pneumatic_trail, 0.5);
        plausible_length(c, "steering.relaxation_length", st->relaxation_length, 2.0);
    }
    const trike_tw_camber_control *cc = &p->camber_control;
    if (cc->present) {
        rc = check(c, "camber_control.", "gain_lateral_acc", cc->gain_lateral_acc, -1, "rad per m/s^2");
        if (rc == TRIKE_OK) rc = check(c, "camber_control.", "gain_roll", cc->gain_roll, -1, "rad/rad");
        if (rc == TRIKE_OK) rc = check(c, "camber_control.", "gain_yaw_rate", cc->gain_yaw_rate, -1, "rad per rad/s");
        if (rc == TRIKE_OK) rc = check(c, "camber_control.", "time_constant", cc->time_constant, 1, "s");
        if (rc == TRIKE_OK && ncamb == 0)
            rc = fail(c, "camber_control", TRIKE_EMODEL, "camber_control needs a wheel with cambered: true");
    }
    return rc;
}

/* ---- assembly ---------------------------------------------------------------------------- */

/* E (n x n), A_p and B_p (p = -1, 0, 1), C_p, D_p: dense row-major scratch */
typedef struct sys {
    int n, m, p;
    double *E, *A[3], *B[3], *C[3], *D[3];
} sys_t;

#define AE(i, j) s->E[(size_t)(i) * s->n + (j)]
#define AA(p, i, j) s->A[(p) + 1][(size_t)(i) * s->n + (j)]
#define AB(p, i, j) s->B[(p) + 1][(size_t)(i) * s->m + (j)]
#define AC(p, i, j) s->C[(p) + 1][(size_t)(i) * s->n + (j)]
#define AD(p, i, j) s->D[(p) + 1][(size_t)(i) * s->m + (j)]

/* where each quantity lives: state, input and output indices (-1: absent) */
typedef struct layout {
    int n, m, p;
    int iv, ir, iphi, iphid, idl, idld, idh, idhd, iz, ith, izd, ithd, igc;
    int iF[3], izu[3], izud[3];
    int iMz, iT, ist[3], icb[3], irv[3];
    int ov, orr, ophi, oay, obeta, odl, odh, oz, oth, ozacc, ogc;
    int otr[3], otf[3];
} layout;

static void make_layout(const trike_three_wheeler *p, layout *L)
{
    const int susp = p->wheel[0].has_suspension, steer = p->steering.present;
    const int flex = steer && p->steering.column_stiffness > 0.0;
    int n = 0, m = 0, q = 0;
    L->iv = n++;
    L->ir = n++;
    L->iphi = n++;
    L->iphid = n++;
    L->idl = steer ? n++ : -1;
    L->idld = steer ? n++ : -1;
    L->idh = flex ? n++ : -1;
    L->idhd = flex ? n++ : -1;
    for (int i = 0; i < 3; i++)
        L->iF[i] = steer && p->steering.relaxation_length > 0.0 && p->wheel[i].steered ? n++ : -1;
    L->iz = susp ? n++ : -1;
    L->ith = susp ? n++ : -1;
    L->izd = susp ? n++ : -1;
    L->ithd = susp ? n++ : -1;
    for (int i = 0; i < 3; i++)
        L->izu[i] = susp ? n++ : -1;
    for (int i = 0; i < 3; i++)
        L->izud[i] = susp ? n++ : -1;
    L->igc = p->camber_control.present ? n++ : -1;
    for (int i = 0; i < 3; i++)
        L->ist[i] = !steer && p->wheel[i].steered ? m++ : -1;
    L->iT = steer ? m++ : -1;
    for (int i = 0; i < 3; i++)
        L->icb[i] = p->wheel[i].cambered ? m++ : -1;
    L->iMz = m++;
    for (int i = 0; i < 3; i++)
        L->irv[i] = susp ? m++ : -1;
    L->ov = q++;
    L->orr = q++;
    L->ophi = q++;
    L->oay = q++;
    L->obeta = q++;
    L->odl = steer ? q++ : -1;
    L->odh = flex ? q++ : -1;
    L->oz = susp ? q++ : -1;
    L->oth = susp ? q++ : -1;
    L->ozacc = susp ? q++ : -1;
    for (int i = 0; i < 3; i++) {
        L->otr[i] = susp ? q++ : -1;
        L->otf[i] = q++;
    }
    L->ogc = p->camber_control.present ? q++ : -1;
    L->n = n;
    L->m = m;
    L->p = q;
}

/* The steering axis leans with the body by lean phi: the steered wheel's roll camber -kappa
 * (1: a fork on the body; 0: an upright that stays level). */
static double steer_lean(const trike_three_wheeler *p)
{
    for (int i = 0; i < 3; i++)
        if (p->wheel[i].steered)
            return -p->wheel[i].roll_camber;
    return 0.0;
}

/* The spin momentum per unit speed I_w / R_w of the steered wheel (0 without). */
static double spin_momentum(const trike_three_wheeler *p)
{
    const trike_tw_steering *st = &p->steering;
    double Rw = st->wheel_radius;
    for (int i = 0; i < 3 && !(Rw > 0.0); i++)
        if (p->wheel[i].steered)
            Rw = p->wheel[i].radius;
    return st->present && st->wheel_spin_inertia > 0.0 ? st->wheel_spin_inertia / Rw : 0.0;
}

/* The static load on the steered wheels, N. */
static double steered_load(const trike_three_wheeler *p, const trike_tw_geometry *g)
{
    double f = 0.0;
    for (int i = 0; i < 3; i++)
        if (p->wheel[i].steered)
            f += g->static_load[i];
    return f;
}

/* The rigid-body, steering and tyre terms (8.1)-(8.6). */
static void assemble_handling(const trike_three_wheeler *p, const trike_tw_geometry *g, const layout *L, sys_t *s)
{
    const trike_tw_steering *st = &p->steering;
    const int flex = L->idh >= 0;
    const double ms = g->sprung_mass;
    const double hr = p->roll_arm, ce = cos(st->caster), se = sin(st->caster);
    const double tn = st->trail * ce, tp = st->pneumatic_trail;
    const double Hu = spin_momentum(p);
    /* inertia on the fork's angle (with a rigid column the handlebar turns with it) */
    const double If = st->inertia + (flex ? 0.0 : st->handlebar_inertia);
    const double lean = steer_lean(p);
    const int iv = L->iv, ir = L->ir, iphi = L->iphi, iphid = L->iphid, idl = L->idl, idld = L->idld;
    AA(0, iphi, iphid) = 1.0;
    /* (8.1) lateral */
    AE(iv, iv) = p->mass;
    AE(iv, iphid) = -ms * hr;
    AA(1, iv, L->ir) = -p->mass; /* -m u r */
    /* (8.2) yaw */
    AE(ir, ir) = p->yaw_inertia;
    AB(0, ir, L->iMz) = 1.0;
    AA(1, ir, iphid) += -lean * Hu; /* -H lean phi' */
    /* (8.3) roll about the roll axis */
    AE(iphid, iphid) = p->roll_inertia + ms * hr * hr;
    AE(iphid, iv) = -ms * hr;
    AA(0, iphid, iphi) = ms * TRIKE_G_ACC * hr - p->roll_stiffness;
    AA(0, iphid, iphid) = -p->roll_damping;
    AA(1, iphid, ir) = ms * hr + lean * Hu; /* m_s h u r + lean H r */
    if (st->present) {
        /* (8.4): the axis's absolute angular acceleration delta'' + c r' - s lean phi'', and
           its reaction in yaw and roll: the kinetic energy I (delta' + c r - s lean phi')^2 / 2
           (yaw_inertia and roll_inertia hold the steering's c^2 I and s^2 I already) */
        const int rows[2] = {idld, L->idhd};
        const double inert[2] = {If, flex ? st->handlebar_inertia : 0.0};
        AA(0, idl, idld) = 1.0;
        for (int k = 0; k < 2; k++) {
            if (rows[k] < 0)
                continue;
            AE(rows[k], rows[k]) = inert[k];
            AE(rows[k], ir) = ce * inert[k];
            AE(rows[k], iphid) = -se * lean * inert[k];
            AE(ir, rows[k]) = ce * inert[k];
            AE(iphid, rows[k]) = -se * lean * inert[k];
            AE(ir, iphid) += -ce * se * lean * inert[k];
            AE(iphid, ir) += -ce * se * lean * inert[k];
        }
        /* gyroscopic moments of the spin H along the axle (skew-symmetric): steer
           -H (c lean phi' + s r); roll +lean H c delta'; yaw +H s delta' */
        AA(1, idld, iphid) += -Hu * ce * lean;
        AA(1, idld, ir) += -Hu * se;
        AA(1, iphid, idld) += lean * Hu * ce;
        AA(1, ir, idld) += Hu * se;
        AA(0, idld, idld) += -st->damping;
        const double fzs = steered_load(p, g);
        AA(0, idld, idl) += fzs * tn * se;      /* flop: the frame drops as the wheel steers */
        AA(0, iphid, idl) += -lean * fzs * tn; /* the load, moved t_n delta aside, rolls the body */
        const int rider = flex ? L->idh : idl, rider_d = flex ? L->idhd : idld;
        AA(0, rider_d, rider) += -st->rider_stiffness;
        AA(0, rider_d, rider_d) += -st->rider_damping;
        AB(0, rider_d, L->iT) = 1.0;
        if (flex) {
            const double kc = st->column_stiffness;
            AA(0, L->idh, L->idhd) = 1.0;
            AA(0, idld, idl) += -kc;
            AA(0, idld, L->idh) += kc;
            AA(0, L->idhd, L->idh) += -kc;
            AA(0, L->idhd, idl) += kc;
        }
    }
    /* tyre forces (8.6), F_i = sum_p u^p (c_p . x + d_p . w), index p + 1 */
    for (int i = 0; i < 3; i++) {
        const trike_tw_wheel *w = &p->wheel[i];
        const int steered = w->steered && st->present;
        double fv[3] = {0}, fr[3] = {0}, fphi[3] = {0}, fdl[3] = {0}, fdld[3] = {0}, fgc[3] = {0};
        double fst[3] = {0}, fcb[3] = {0};
        fv[0] = -w->cornering_stiffness;
        fr[0] = -w->cornering_stiffness * w->x;
        fphi[1] = w->camber_stiffness * w->roll_camber;
        if (steered) {
            /* heading c delta, inclination s delta; the contact point's -t_n delta' */
            fdl[1] = w->cornering_stiffness * ce + w->camber_stiffness * se;
            fdld[0] = w->cornering_stiffness * tn;
        }
        if (w->steered && !st->present)
            fst[1] = w->cornering_stiffness;
        if (w->cambered) {
            fcb[1] = w->camber_stiffness;
            if (L->igc >= 0)
                fgc[1] = w->camber_stiffness;
        }
        /* rows receiving F_i: lateral, yaw (at x_i - t_p), steer (arm t_n + c t_p) */
        const int rows[3] = {iv, ir, steered ? idld : -1};
        const double fac[3] = {1.0, w->x - (steered ? tp : 0.0), -(tn + ce * tp)};
        if (steered) {
            /* the normal load's moment on the axis leaning by gamma: F_z t_n gamma */
            const double fl = g->static_load[i] * tn;
            AA(0, idld, iphi) += fl * w->roll_camber;
            if (w->cambered && L->igc >= 0) AA(0, idld, L->igc) += fl;
            if (L->icb[i] >= 0) AB(0, idld, L->icb[i]) += fl;
        }
        const int f = L->iF[i];
        if (f >= 0) {
            /* sigma F' = u (C alpha + C_g gamma) - u F: the static coefficients one power up */
            AE(f, f) = st->relaxation_length;
            AA(1, f, f) = -1.0;
            for (int q = 0; q < 2; q++) {
                AA(q, f, iv) += fv[q];
                AA(q, f, ir) += fr[q];
                AA(q, f, iphi) += fphi[q];
                if (idl >= 0) AA(q, f, idl) += fdl[q];
                if (idld >= 0) AA(q, f, idld) += fdld[q];
                if (L->igc >= 0) AA(q, f, L->igc) += fgc[q];
                if (L->icb[i] >= 0) AB(q, f, L->icb[i]) += fcb[q];
            }
            for (int k = 0; k < 3; k++)
                if (rows[k] >= 0)
                    AA(0, rows[k], f) += fac[k];
            continue;
        }
        for (int k = 0; k < 3; k++) {
            if (rows[k] < 0)
                continue;
            for (int q = -1; q <= 1; q++) {
                AA(q, rows[k], iv) += fac[k] * fv[q + 1];
                AA(q, rows[k], ir) += fac[k] * fr[q + 1];
                AA(q, rows[k], iphi) += fac[k] * fphi[q + 1];
                if (idl >= 0) AA(q, rows[k], idl) += fac[k] * fdl[q + 1];
                if (idld >= 0) AA(q, rows[k], idld) += fac[k] * fdld[q + 1];
                if (L->igc >= 0) AA(q, rows[k], L->igc) += fac[k] * fgc[q + 1];
                if (L->ist[i] >= 0) AB(q, rows[k], L->ist[i]) += fac[k] * fst[q + 1];
                if (L->icb[i] >= 0) AB(q, rows[k], L->icb[i]) += fac[k] * fcb[q + 1];
            }
        }
    }
}

/* (8.7) ride: F_si = -k_i D_i - c_i D_i', D_i = z + y_i phi - x_i theta - z_ui */
static void assemble_ride(const trike_three_wheeler *p, const trike_tw_geometry *g, const layout *L, sys_t *s)
{
    const double ms = g->sprung_mass;
    AA(0, L->iz, L->izd) = 1.0;
    AA(0, L->ith, L->ithd) = 1.0;
    AE(L->izd, L->izd) = ms;
    AE(L->ithd, L->ithd) = p->pitch_inertia;
    for (int i = 0; i < 3; i++) {
        const trike_tw_wheel *w = &p->wheel[i];
        const trike_tw_suspension *su = &w->suspension;
        AA(0, L->izu[i], L->izud[i]) = 1.0;
        AE(L->izud[i], L->izud[i]) = su->unsprung_mass;
        const int pos[4] = {L->iz, L->iphi, L->ith, L->izu[i]}, vel[4] = {L->izd, L->iphid, L->ithd, L->izud[i]};
        const double gq[4] = {1.0, w->y, -w->x, -1.0};
        /* rows receiving F_si with factor: heave 1, pitch -x_i, roll y_i, wheel -1 */
        const int rows[4] = {L->izd, L->ithd, L->iphid, L->izud[i]};
        const double f[4] = {1.0, -w->x, w->y, -1.0};
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++) {
                AA(0, rows[r], pos[c]) += -f[r] * su->stiffness * gq[c];
                AA(0, rows[r], vel[c]) += -f[r] * su->damping * gq[c];
            }
        AA(0, L->izud[i], L->izu[i]) += -su->tyre_stiffness;
        AB(0, L->izud[i], L->irv[i]) = su->tyre_stiffness;
    }
}

/* outputs that are states or combinations of states and inputs */
static void assemble_outputs(const trike_three_wheeler *p, const layout *L, sys_t *s)
{
    AC(0, L->ov, L->iv) = 1.0;
    AC(0, L->orr, L->ir) = 1.0;
    AC(0, L->ophi, L->iphi) = 1.0;
    AC(-1, L->obeta, L->iv) = 1.0; /* v / u */
    if (L->odl >= 0) AC(0, L->odl, L->idl) = 1.0;
    if (L->odh >= 0) AC(0, L->odh, L->idh) = 1.0;
    if (L->oz >= 0) {
        AC(0, L->oz, L->iz) = 1.0;
        AC(0, L->oth, L->ith) = 1.0;
        for (int i = 0; i < 3; i++) {
            const trike_tw_wheel *w = &p->wheel[i];
            AC(0, L->otr[i], L->iz) = 1.0;
            AC(0, L->otr[i], L->iphi) = w->y;
            AC(0, L->otr[i], L->ith) = -w->x;
            AC(0, L->otr[i], L->izu[i]) = -1.0;
            AC(0, L->otf[i], L->izu[i]) = -w->suspension.tyre_stiffness;
            AD(0, L->otf[i], L->irv[i]) = w->suspension.tyre_stiffness;
        }
    }
    if (L->ogc >= 0) AC(0, L->ogc, L->igc) = 1.0;
}

/* Rows of E^-1 [A_p B_p]: the accelerations v', phi'', z'' enter the lateral acceleration,
 * body acceleration, tyre-load outputs (8.9) and the camber law (8.8). */
static int assemble_accelerations(const trike_three_wheeler *p, const trike_tw_geometry *g, const double Sinv[3][3],
                                  const layout *L, sys_t *s, double *rcond)
{
    const int n = s->n, m = s->m;
    const double ms = g->sprung_mass, hr = p->roll_arm;
    trike_lsolver ls;
    trike_mat Em = {0}, blk[6] = {{0}};
    const trike_mat *rhs[6];
    int rc = trike_lsolve_alloc(&ls, n, 3 * (n + m));
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&Em, n, n);
    for (int q = 0; rc == TRIKE_OK && q < 3; q++) {
        rc = trike_mat_alloc(&blk[2 * q], n, n);
        if (rc == TRIKE_OK) rc = trike_mat_alloc(&blk[2 * q + 1], n, m);
    }
    if (rc == TRIKE_OK) {
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                TRIKE_MAT_AT(Em, i, j) = AE(i, j);
        for (int q = 0; q < 3; q++) {
            for (int i = 0; i < n; i++) {
                for (int j = 0; j < n; j++)
                    TRIKE_MAT_AT(blk[2 * q], i, j) = s->A[q][(size_t)i * n + j];
                for (int j = 0; j < m; j++)
                    TRIKE_MAT_AT(blk[2 * q + 1], i, j) = s->B[q][(size_t)i * m + j];
            }
            rhs[2 * q] = &blk[2 * q];
            rhs[2 * q + 1] = &blk[2 * q + 1];
        }
        rc = trike_lsolve(&ls, &Em, rhs, 6, TRIKE_SOS_RCOND_MIN, rcond);
    }
    if (rc == TRIKE_OK) {
        /* output rows gaining c_v v' + c_phi phi'' + c_z z'' (each X row times a factor) */
        typedef struct {
            int out, is_state; /* into C/D (0) or into the camber row of A/B (1) */
            double cv, cphi, cz;
        } acc_row;
        acc_row rows[6];
        int nr = 0;
        const double M_ay = -(p->mass * p->cg_height - ms * hr), M_phidd = ms * hr * g->roll_axis_height;
        rows[nr++] = (acc_row){L->oay, 0, 1.0, 0.0, 0.0};
        if (L->ozacc >= 0) rows[nr++] = (acc_row){L->ozacc, 0, 0.0, 0.0, 1.0};
        for (int i = 0; i < 3; i++)
            rows[nr++] = (acc_row){L->otf[i], 0, Sinv[i][2] * M_ay, Sinv[i][2] * M_phidd, 0.0};
        if (L->igc >= 0) rows[nr++] = (acc_row){L->igc, 1, p->camber_control.gain_lateral_acc, 0.0, 0.0};
        const double *X = ls.x;
#define XR(q, i, j) X[(size_t)(i) + (size_t)((q) * (n + m) + (j)) * n]
        for (int k = 0; k < nr; k++) {
            const acc_row *a = &rows[k];
            for (int q = 0; q < 3; q++)
                for (int j = 0; j < n + m; j++) {
                    double v = a->cv * XR(q, L->iv, j) + a->cphi * XR(q, L->iphid, j) +
                               (L->izd >= 0 ? a->cz * XR(q, L->izd, j) : 0.0);
                    if (j < n)
                        *(a->is_state ? &AA(q - 1, a->out, j) : &AC(q - 1, a->out, j)) += v;
                    else
                        *(a->is_state ? &AB(q - 1, a->out, j - n) : &AD(q - 1, a->out, j - n)) += v;
                }
            /* a_y = v' + u r */
            if (a->cv != 0.0)
                *(a->is_state ? &AA(1, a->out, L->ir) : &AC(1, a->out, L->ir)) += a->cv;
        }
#undef XR
        /* the roll stiffness and damping besides the springs: their moment through the
           wheels' statics; the springs' own share is k_t (r - z_u). Where the steering axis
           does not lean with the body (lean < 1), the spin's moment H r and the steered load
           displaced by -t_n delta reach the ground without rolling the body. */
        const double free_share = 1.0 - steer_lean(p), Hu = spin_momentum(p);
        const double tnFz = p->steering.trail * cos(p->steering.caster) * steered_load(p, g);
        for (int i = 0; i < 3; i++) {
            AC(0, L->otf[i], L->iphi) += -Sinv[i][2] * p->roll_stiffness;
            AC(0, L->otf[i], L->iphid) += -Sinv[i][2] * p->roll_damping;
            if (L->idl >= 0 && free_share != 0.0) {
                AC(1, L->otf[i], L->ir) += -Sinv[i][2] * free_share * Hu;
                AC(0, L->otf[i], L->idl) += Sinv[i][2] * free_share * tnFz;
            }
        }
        if (L->igc >= 0) {
            const trike_tw_camber_control *cc = &p->camber_control;
            AE(L->igc, L->igc) = cc->time_constant;
            AA(0, L->igc, L->iphi) += cc->gain_roll;
            AA(0, L->igc, L->ir) += cc->gain_yaw_rate;
            AA(0, L->igc, L->igc) += -1.0;
        }
    }
    trike_mat_free(&Em);
    for (int q = 0; q < 6; q++)
        trike_mat_free(&blk[q]);
    trike_lsolve_free(&ls);
    return rc;
}

static int add_name(trike_names *nm, int *k, const char *fmt, const char *arg)
{
    char buf[64];
    snprintf(buf, sizeof buf, fmt, arg);
    return trike_names_set(nm, (*k)++, buf);
}

static int set_names(const trike_three_wheeler *p, const layout *L, trike_model *md)
{
    const int n = L->n, m = L->m, q = L->p;
    trike_names *states = trike_model_names_of(md, TRIKE_MODEL_STATES);
    trike_names *labels = trike_model_names_of(md, TRIKE_MODEL_LABELS);
    trike_names *inputs = trike_model_names_of(md, TRIKE_MODEL_INPUTS);
    trike_names *outputs = trike_model_names_of(md, TRIKE_MODEL_OUTPUTS);
    int rc = trike_names_alloc(states, n, "x");
    if (rc == TRIKE_OK) rc = trike_names_alloc(labels, n, "x");
    if (rc == TRIKE_OK) rc = trike_names_alloc(inputs, m, "w");
    if (rc == TRIKE_OK) rc = trike_names_alloc(outputs, q, "y");
    if (rc != TRIKE_OK)
        return rc;
    char sn[64][48], ln[64][48];
#define NAME(i, s, l)                                                                                              \
    do {                                                                                                           \
        if ((i) >= 0) {                                                                                            \
            snprintf(sn[i], sizeof sn[i], "%s", s);                                                                \
            snprintf(ln[i], sizeof ln[i], "%s", l);                                                                \
        }                                                                                                          \
    } while (0)
    NAME(L->iv, "lateral_velocity", "yaw/sideslip");
    NAME(L->ir, "yaw_rate", "yaw/sideslip");
    NAME(L->iphi, "roll", "roll");
    NAME(L->iphid, "d_roll", "roll");
    NAME(L->idl, "steer", "wobble");
    NAME(L->idld, "d_steer", "wobble");
    NAME(L->idh, "handlebar", "wobble");
    NAME(L->idhd, "d_handlebar", "wobble");
    NAME(L->iz, "heave", "bounce");
    NAME(L->izd, "d_heave", "bounce");
    NAME(L->ith, "pitch", "pitch");
    NAME(L->ithd, "d_pitch", "pitch");
    NAME(L->igc, "camber_actuator", "camber actuator");
    for (int i = 0; i < 3; i++) {
        const char *w = p->wheel[i].name;
        char a[48], b[48];
        snprintf(a, sizeof a, "tyre_force_y_%s", w);
        snprintf(b, sizeof b, "tyre lag %s", w);
        NAME(L->iF[i], a, b);
        snprintf(a, sizeof a, "wheel_%s", w);
        snprintf(b, sizeof b, "wheel hop %s", w);
        NAME(L->izu[i], a, b);
        snprintf(a, sizeof a, "d_wheel_%s", w);
        NAME(L->izud[i], a, b);
    }
#undef NAME
    for (int i = 0; rc == TRIKE_OK && i < n; i++) {
        rc = trike_names_set(states, i, sn[i]);
        if (rc == TRIKE_OK) rc = trike_names_set(labels, i, ln[i]);
    }
    int k = 0;
    for (int i = 0; rc == TRIKE_OK && i < 3; i++)
        if (L->ist[i] >= 0) rc = add_name(inputs, &k, "steer_%s", p->wheel[i].name);
    if (rc == TRIKE_OK && L->iT >= 0) rc = add_name(inputs, &k, "%s", "T_steer");
    for (int i = 0; rc == TRIKE_OK && i < 3; i++)
        if (L->icb[i] >= 0) rc = add_name(inputs, &k, "camber_%s", p->wheel[i].name);
    if (rc == TRIKE_OK) rc = add_name(inputs, &k, "%s", "Mz");
    for (int i = 0; rc == TRIKE_OK && i < 3; i++)
        if (L->irv[i] >= 0) rc = add_name(inputs, &k, "road_%s", p->wheel[i].name);
    k = 0;
    const char *fixed[5] = {"lateral_velocity", "yaw_rate", "roll", "lateral_acc", "sideslip"};
    for (int i = 0; rc == TRIKE_OK && i < 5; i++)
        rc = add_name(outputs, &k, "%s", fixed[i]);
    if (rc == TRIKE_OK && L->odl >= 0) rc = add_name(outputs, &k, "%s", "steer");
    if (rc == TRIKE_OK && L->odh >= 0) rc = add_name(outputs, &k, "%s", "handlebar");
    if (rc == TRIKE_OK && L->oz >= 0) {
        rc = add_name(outputs, &k, "%s", "heave");
        if (rc == TRIKE_OK) rc = add_name(outputs, &k, "%s", "pitch");
        if (rc == TRIKE_OK) rc = add_name(outputs, &k, "%s", "body_acc");
    }
    for (int i = 0; rc == TRIKE_OK && i < 3; i++) {
        if (L->otr[i] >= 0) rc = add_name(outputs, &k, "travel_%s", p->wheel[i].name);
        if (rc == TRIKE_OK) rc = add_name(outputs, &k, "tyre_force_%s", p->wheel[i].name);
    }
    if (rc == TRIKE_OK && L->ogc >= 0) rc = add_name(outputs, &k, "%s", "camber");
    if (rc == TRIKE_OK) rc = trike_names_copy(states, trike_model_names_of(md, TRIKE_MODEL_COORDS));
    return rc;
}

/* label weights: amplitudes made comparable as angles (rad): sideslip v/u, yaw angle
   r/|lambda|, roll, steer, pitch; lengths over the wheelbase; tyre forces over C_alpha
   (a slip angle); rates of coordinates do not vote (theory.md 8.4) */
static void set_label_weights(const trike_three_wheeler *p, const trike_tw_geometry *g, const layout *L,
                              trike_vehicle_data *vd)
{
    if (L->n > TRIKE_VEHICLE_MAX_LABELLED)
        return;
    double ca0 = 1.0;
    for (int i = 0; i < 3; i++)
        if (p->wheel[i].steered)
            ca0 = p->wheel[i].cornering_stiffness;
    /* translations over half the wheelbase: a pitch angle theta moves the axles by about
       L theta / 2, so a heave z compares with theta as z / (L / 2) */
    const double len = fmax(0.5 * g->wheelbase, 0.25);
    vd->has_label_weights = 1;
    vd->label_uref = fmax(p->speed, 1.0);
    vd->label_len = len;
    vd->label_steer = L->idl;
    vd->label_handlebar = L->idh;
    vd->label_weight[L->iv] = 1.0;
    vd->label_by_angle[L->iv] = 2;
    vd->label_weight[L->ir] = 1.0;
    vd->label_by_angle[L->ir] = 1;
    vd->label_weight[L->iphi] = 1.0;
    if (L->idl >= 0) vd->label_weight[L->idl] = 1.0;
    if (L->idh >= 0) vd->label_weight[L->idh] = 1.0;
    if (L->iz >= 0) {
        vd->label_weight[L->iz] = 1.0 / len;
        vd->label_weight[L->ith] = 1.0;
        for (int i = 0; i < 3; i++)
            vd->label_weight[L->izu[i]] = 1.0 / len;
    }
    for (int i = 0; i < 3; i++)
        if (L->iF[i] >= 0)
            vd->label_weight[L->iF[i]] = 0.25 / ca0; /* a lag state votes weakly */
    if (L->igc >= 0) vd->label_weight[L->igc] = 0.25; /* the actuator follows the vehicle */
}

/* E, A, B, C, D into the model's speed-dependent matrices (powers -1..1 where non-zero) */
static int store(const sys_t *s, trike_model *md)
{
    const int n = s->n, m = s->m, q = s->p;
    trike_model_set_dims(md, n, m, q, n, 0);
    trike_model_set_nmat(md, 5);
    static const char *const mn[5] = {"A", "B", "C", "D", "E"};
    const int rows5[5] = {n, n, q, q, n}, cols5[5] = {n, m, n, m, n};
    int rc = TRIKE_OK;
    for (int k = 0; k < 5 && rc == TRIKE_OK; k++) {
        trike_spmat *slot = trike_model_slot(md, k, mn[k]);
        trike_model_slot_given(md, k, 0, 0);
        slot->rows = rows5[k];
        slot->cols = cols5[k];
        for (int pw = -1; pw <= 1 && rc == TRIKE_OK; pw++) {
            const double *src = k == 0 ? s->A[pw + 1] : k == 1 ? s->B[pw + 1] : k == 2 ? s->C[pw + 1]
                              : k == 3 ? s->D[pw + 1] : (pw == 0 ? s->E : NULL);
            if (!src)
                continue;
            int nz = 0;
            for (size_t i = 0; i < (size_t)rows5[k] * cols5[k]; i++)
                nz |= src[i] != 0.0;
            if (!nz && pw != 0)
                continue;
            trike_mat *T;
            rc = trike_spmat_term(slot, pw, &T);
            for (int i = 0; rc == TRIKE_OK && i < rows5[k]; i++)
                for (int j = 0; j < cols5[k]; j++)
                    TRIKE_MAT_AT(*T, i, j) = src[(size_t)i * cols5[k] + j];
        }
    }
    return rc;
}

int trike_vehicle_build_three_wheeler(const trike_three_wheeler *p, trike_model *md, trike_diag *diag)
{
    ctx c = {md, diag};
    trike_tw_geometry g;
    double Sinv[3][3];
    memset(&g, 0, sizeof g);
    trike_model_set_err_key(md, "");
    int rc = validate(&c, p, &g, Sinv);
    if (rc != TRIKE_OK)
        return rc;
    trike_model_set_kind(md, TRIKE_KIND_THREE_WHEELER);
    if (p->name[0])
        trike_model_set_name(md, p->name);
    if (p->speed >= 0.0)
        trike_model_set_speed(md, p->speed);
    layout L;
    make_layout(p, &L);
    sys_t S = {L.n, L.m, L.p, NULL, {0}, {0}, {0}, {0}}, *s = &S;
    S.E = calloc((size_t)L.n * L.n, sizeof(double));
    int ok = S.E != NULL;
    for (int q = 0; q < 3; q++) {
        S.A[q] = calloc((size_t)L.n * L.n, sizeof(double));
        S.B[q] = calloc((size_t)L.n * L.m, sizeof(double));
        S.C[q] = calloc((size_t)L.p * L.n, sizeof(double));
        S.D[q] = calloc((size_t)L.p * L.m, sizeof(double));
        ok = ok && S.A[q] && S.B[q] && S.C[q] && S.D[q];
    }
    if (!ok)
        rc = fail(&c, "", TRIKE_ENOMEM, "out of memory");
    if (rc == TRIKE_OK) {
        for (int i = 0; i < L.n; i++)
            AE(i, i) = 1.0;
        assemble_handling(p, &g, &L, s);
        if (L.iz >= 0)
            assemble_ride(p, &g, &L, s);
        assemble_outputs(p, &L, s);
        double rcond = 0.0;
        rc = assemble_accelerations(p, &g, Sinv, &L, s, &rcond);
        if (rc == TRIKE_ESINGULAR || rc == TRIKE_EDOMAIN)
            rc = fail(&c, "", TRIKE_EMODEL,
                      "the vehicle's mass matrix is singular (reciprocal condition number %.3g): check the "
                      "masses and inertias (the steering inertia's share of yaw_inertia and roll_inertia)",
                      rcond);
        else if (rc != TRIKE_OK)
            rc = fail(&c, "", rc, "out of memory");
    }
    if (rc == TRIKE_OK) rc = store(s, md);
    if (rc == TRIKE_OK) rc = set_names(p, &L, md);
    if (rc == TRIKE_OK) {
        trike_vehicle_data vd;
        memset(&vd, 0, sizeof vd);
        vd.tw = *p;
        vd.twg = g;
        set_label_weights(p, &g, &L, &vd);
        double cf = 0, cr = 0;
        for (int i = 0; i < 3; i++)
            *(p->wheel[i].x > 0 ? &cf : &cr) += p->wheel[i].cornering_stiffness;
        static const char *const pn[] = {"mass [kg]", "sprung_mass [kg]", "cg_height [m]", "roll_arm [m]",
                                         "roll_axis_height [m]", "wheelbase [m]", "track [m]",
                                         "cg_from_single_axle [m]", "front_cornering_stiffness [N/rad]",
                                         "rear_cornering_stiffness [N/rad]"};
        const double pv[] = {p->mass, g.sprung_mass, p->cg_height, p->roll_arm,
                             g.roll_axis_height, g.wheelbase, g.track, g.cg_to_single, cf, cr};
        trike_model_set_params(md, (int)(sizeof pv / sizeof pv[0]), pn, pv);
        rc = trike_model_set_kind_data(md, trike_vehicle_ops(&vd), &vd, sizeof vd);
        if (rc != TRIKE_OK)
            rc = fail(&c, "", rc, "out of memory");
    } else if (rc == TRIKE_ENOMEM) {
        rc = fail(&c, "", TRIKE_ENOMEM, "out of memory");
    }
    free(S.E);
    for (int q = 0; q < 3; q++) {
        free(S.A[q]);
        free(S.B[q]);
        free(S.C[q]);
        free(S.D[q]);
    }
    return rc;
}

const trike_three_wheeler *trike_model_three_wheeler(const trike_model *md)
{
    const trike_vehicle_data *vd = trike_vehicle_data_of(md);
    return vd && trike_model_kind(md) == TRIKE_KIND_THREE_WHEELER ? &vd->tw : NULL;
}

const trike_tw_geometry *trike_model_tw_geometry(const trike_model *md)
{
    const trike_vehicle_data *vd = trike_vehicle_data_of(md);
    return vd && trike_model_kind(md) == TRIKE_KIND_THREE_WHEELER ? &vd->twg : NULL;
}
