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
    p->steering.bending.mass = -1.0;
    p->steering.bending.diametral_inertia = -1.0;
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

static double rotor_inertia(const trike_three_wheeler *p, double *wheels);
static double wheel_mass(const trike_three_wheeler *p);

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

/* the steering section (with nsteer steered wheels) and its bending */
static int validate_steering(ctx *c, const trike_three_wheeler *p, int nsteer)
{
    const trike_tw_steering *st = &p->steering;
    int rc = check(c, "steering.", "inertia", st->inertia, 1, "kg m^2 about the steering axis");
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
    const trike_tw_bending *b = &st->bending;
    if (rc == TRIKE_OK && b->present) {
        rc = check(c, "steering.bending.", "stiffness", b->stiffness, 1, "N m/rad");
        if (rc == TRIKE_OK) rc = check(c, "steering.bending.", "damping", b->damping, 0, "N m s/rad");
        if (rc == TRIKE_OK) rc = check(c, "steering.bending.", "axis_height", b->axis_height, 1, "m above the ground");
        if (rc == TRIKE_OK && !(b->mass < 0.0))
            rc = check(c, "steering.bending.", "mass", b->mass, 0, "kg");
        if (rc == TRIKE_OK && !(b->diametral_inertia < 0.0))
            rc = check(c, "steering.bending.", "diametral_inertia", b->diametral_inertia, 0, "kg m^2");
        if (rc == TRIKE_OK && nsteer != 1)
            rc = fail(c, "steering.bending", TRIKE_EMODEL,
                      "steering.bending needs a single steered wheel, the model has %d", nsteer);
        if (rc == TRIKE_OK)
            plausible_length(c, "steering.bending.axis_height", b->axis_height, 2.0);
    }
    if (rc != TRIKE_OK)
        return rc;
    plausible_length(c, "steering.trail", st->trail, 0.5);
    plausible_length(c, "steering.pneumatic_trail", st->pneumatic_trail, 0.5);
    plausible_length(c, "steering.relaxation_length", st->relaxation_length, 2.0);
    double wheels;
    if (!(rotor_inertia(p, &wheels) >= 0.0)) {
        /* a trail given in mm puts the wheel far from the axis: say that, at the trail */
        if (fabs(st->trail) > 0.5)
            return fail(c, "steering.trail", TRIKE_EMODEL,
                        "steering.trail = %g m is implausible (%g m, given in mm?): it puts the wheel centre %.3g m "
                        "from the steering axis, more than steering.inertia (%g kg m^2) can hold",
                        st->trail, st->trail / 1000.0, sqrt(fmax(wheels, 0.0) / fmax(wheel_mass(p), 1e-300)), st->inertia);
        return fail(c, "steering.inertia", TRIKE_EMODEL,
                    "steering.inertia (%g kg m^2) is the whole assembly about the steering axis and must hold "
                    "its wheel's diametral inertia and m_w d_W^2 (%g kg m^2)",
                    st->inertia, wheels);
    }
    return TRIKE_OK;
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
    double mu = 0.0, mur = 0.0, mux = 0.0;
    for (int i = 0; i < 3; i++)
        if (susp) {
            mu += p->wheel[i].suspension.unsprung_mass;
            mur += p->wheel[i].suspension.unsprung_mass * p->wheel[i].radius;
            mux += p->wheel[i].suspension.unsprung_mass * p->wheel[i].x;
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
    g->sprung_cg_x = -mux / ms;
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
    if (p->steering.present && (rc = validate_steering(c, p, nsteer)) != TRIKE_OK)
        return rc;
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
    int iv, ir, iphi, iphid, idl, idld, idh, idhd, ib, ibd, iz, ith, izd, ithd, igc;
    int iF[3], izu[3], izud[3];
    int iMz, iT, ist[3], icb[3], irv[3];
    int ov, orr, ophi, oay, obeta, odl, odh, obend, oz, oth, ozacc, ogc;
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
    const int bend = steer && p->steering.bending.present;
    L->ib = bend ? n++ : -1;
    L->ibd = bend ? n++ : -1;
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
    L->obend = bend ? q++ : -1;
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

/* The steered wheel as a body on the assembly (theory.md 8.2 item 9, 8.7): its centre at height
 * R above its contact point, e = R s - t c ahead of the steering axis (perpendicular to it), its
 * mass m_w and diametral inertia I_d; with bending, the lateral levers per unit bending angle of
 * its centre (b_W) and of its contact point (l_C) about the bending axis. */
typedef struct front {
    double R, e, mw, Id;
    double bW, lC;
} front;

static void front_body(const trike_three_wheeler *p, int i, front *f)
{
    const trike_tw_steering *st = &p->steering;
    const trike_tw_wheel *w = &p->wheel[i];
    const double ce = cos(st->caster), se = sin(st->caster);
    f->R = w->radius > 0.0 ? w->radius : st->wheel_radius;
    f->e = f->R * se - st->trail * ce;
    f->mw = st->bending.present && st->bending.mass >= 0.0 ? st->bending.mass
            : w->has_suspension                            ? w->suspension.unsprung_mass
                                                           : 0.0;
    f->Id = st->bending.present && st->bending.diametral_inertia >= 0.0 ? st->bending.diametral_inertia
                                                                        : 0.5 * st->wheel_spin_inertia;
    f->lC = st->bending.present ? st->bending.axis_height / ce - st->trail * se : 0.0;
    f->bW = st->bending.present ? f->lC - f->R * ce : 0.0;
}

/* the steered wheels' mass (for messages) */
static double wheel_mass(const trike_three_wheeler *p)
{
    double m = 0.0;
    for (int i = 0; i < 3; i++)
        if (p->wheel[i].steered) {
            front f;
            front_body(p, i, &f);
            m += f.mw;
        }
    return m;
}

/* The rotor's share of the steering inertia: the assembly less its wheels' I_d + m_w e^2, the
 * handlebar's with a rigid column; negative when steering.inertia cannot hold the wheels. */
static double rotor_inertia(const trike_three_wheeler *p, double *wheels)
{
    double w = 0.0;
    for (int i = 0; i < 3; i++)
        if (p->wheel[i].steered) {
            front f;
            front_body(p, i, &f);
            w += f.Id + f.mw * f.e * f.e;
        }
    *wheels = w;
    return p->steering.inertia - w;
}

/* The mechanical velocities v, r, phi', delta', beta' (index 0..4; -1 where absent): the rows
 * and columns of the mass matrix that the bodies fill. */
enum { QV, QR, QP, QD, QB, NQ };

/* adds m Jy Jy^T + Id (Jx Jx^T + Jz Jz^T) + Ir Jl Jl^T of one body to E; the entries among v
 * and r are the vehicle's totals (mass, yaw_inertia, and sum m x = 0), and the roll's own
 * entry holds the rotational inertia of what rolls (roll_inertia), so only a body's mass adds
 * to it */
static void add_body(sys_t *s, const int *q, const double *Jy, const double *Jx, const double *Jz,
                     const double *Jl, double m, double Id, double Ir)
{
    for (int a = 0; a < NQ; a++)
        for (int b = 0; b < NQ; b++) {
            if (q[a] < 0 || q[b] < 0 || (a <= QR && b <= QR))
                continue;
            double v = m * Jy[a] * Jy[b];
            if (!(a == QP && b == QP))
                v += Id * (Jx[a] * Jx[b] + Jz[a] * Jz[b]) + Ir * Jl[a] * Jl[b];
            AE(q[a], q[b]) += v;
        }
}

/* (8.4), (8.7): the rotor, the handlebar, the steered wheels as bodies, the spin's gyroscopic
   moments, the load's and the wheel's weight's stiffness, damper, rider, column and bending */
static void assemble_steering(const trike_three_wheeler *p, const trike_tw_geometry *g, const layout *L, sys_t *s)
{
    const trike_tw_steering *st = &p->steering;
    const int flex = L->idh >= 0;
    const double ce = cos(st->caster), se = sin(st->caster);
    const double tn = st->trail * ce;
    const double Hu = spin_momentum(p);
    const double lean = steer_lean(p);
    const int iv = L->iv, ir = L->ir, iphi = L->iphi, iphid = L->iphid, idl = L->idl, idld = L->idld;
    const int q[NQ] = {iv, ir, iphid, idld, L->ibd};
    /* (8.4): the rotor (fork, and the handlebar with a rigid column) on the axis's absolute
       angular velocity delta' + c r - s lean phi'; the handlebar of a flexible column a
       rotor of its own on delta_h */
    double wheels;
    const double Ir = rotor_inertia(p, &wheels) + (flex ? 0.0 : st->handlebar_inertia);
    const double Jl[NQ] = {0.0, ce, -se * lean, 1.0, 0.0}, zero[NQ] = {0};
    AA(0, idl, idld) = 1.0;
    AE(idld, idld) = 0.0; /* the rows the bodies fill (E starts as the identity) */
    if (flex) AE(L->idhd, L->idhd) = 0.0;
    if (L->ibd >= 0) AE(L->ibd, L->ibd) = 0.0;
    add_body(s, q, zero, zero, zero, Jl, 0.0, 0.0, Ir);
    if (flex) {
        const int qh[NQ] = {iv, ir, iphid, L->idhd, -1};
        add_body(s, qh, zero, zero, zero, Jl, 0.0, 0.0, st->handlebar_inertia);
    }
    /* each steered wheel: its centre's lateral velocity v + x r - lean R phi' + e delta'
       + b_W beta', its carrier's angular velocity omega = (lean phi' - s delta' + c beta',
       0, r + c delta' + s beta') */
    const double Jx[NQ] = {0.0, 0.0, lean, -se, ce}, Jz[NQ] = {0.0, 1.0, 0.0, ce, se};
    for (int i = 0; i < 3; i++) {
        if (!p->wheel[i].steered)
            continue;
        front f;
        front_body(p, i, &f);
        const double Jy[NQ] = {1.0, p->wheel[i].x, -lean * f.R, f.e, f.bW};
        add_body(s, q, Jy, Jx, Jz, zero, f.mw, f.Id, 0.0);
        /* the frame's u r on the body's mass (the v row has it in -m u r, the yaw row's
           sum m x u r is 0) */
        for (int a = QP; a < NQ; a++)
            if (q[a] >= 0) AA(1, q[a], ir) += -f.mw * Jy[a];
        /* gravity on the wheel at its centre height to second order:
           dz_W = c b_W beta^2/2 - e s delta^2/2 - s b_W delta beta - R (lean phi)^2/2
                  + e lean phi delta + b_W lean phi beta                             (8.7e) */
        const double wg = f.mw * TRIKE_G_ACC;
        AA(0, idld, idl) += wg * f.e * se;
        AA(0, idld, iphi) += -wg * f.e * lean;
        AA(0, iphid, idl) += -wg * f.e * lean;
        AA(0, iphid, iphi) += wg * f.R * lean * lean;
        if (L->ib >= 0) {
            /* and the load F_z through the contact point, whose height over the frame is
               z_C = t_n s delta^2/2 + c l_C beta^2/2 - s l_C delta beta - t_n lean phi delta
                     + l_C lean phi beta                                              (8.7d) */
            const double fz = g->static_load[i];
            AA(0, L->ibd, L->ib) += -wg * ce * f.bW + fz * ce * f.lC;
            AA(0, L->ibd, idl) += wg * se * f.bW - fz * se * f.lC;
            AA(0, idld, L->ib) += wg * se * f.bW - fz * se * f.lC;
            AA(0, L->ibd, iphi) += -wg * f.bW * lean + fz * f.lC * lean;
            AA(0, iphid, L->ib) += -wg * f.bW * lean + fz * f.lC * lean;
        }
    }
    /* gyroscopic moments of the spin H along the axle: the generalized forces
       H (Jx Jz^T - Jz Jx^T) w, skew-symmetric (they do no work) */
    for (int a = 0; a < NQ; a++)
        for (int b = 0; b < NQ; b++)
            if (q[a] >= 0 && q[b] >= 0)
                AA(1, q[a], q[b]) += Hu * (Jx[a] * Jz[b] - Jz[a] * Jx[b]);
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
    if (L->ib >= 0) {
        AA(0, L->ib, L->ibd) = 1.0;
        AA(0, L->ibd, L->ib) += -st->bending.stiffness;
        AA(0, L->ibd, L->ibd) += -st->bending.damping;
    }
}

/* (8.6) the tyres' side forces, on the bent wheel (8.7), with their lag */
static void assemble_tyres(const trike_three_wheeler *p, const trike_tw_geometry *g, const layout *L, sys_t *s)
{
    const trike_tw_steering *st = &p->steering;
    const double ce = cos(st->caster), se = sin(st->caster);
    const double tn = st->trail * ce, tp = st->pneumatic_trail;
    const int iv = L->iv, ir = L->ir, iphi = L->iphi, idl = L->idl, idld = L->idld;
    /* tyre forces (8.6), F_i = sum_p u^p (c_p . x + d_p . w), index p + 1 */
    for (int i = 0; i < 3; i++) {
        const trike_tw_wheel *w = &p->wheel[i];
        const int steered = w->steered && st->present;
        double fv[3] = {0}, fr[3] = {0}, fphi[3] = {0}, fdl[3] = {0}, fdld[3] = {0}, fgc[3] = {0};
        double fst[3] = {0}, fcb[3] = {0}, fb[3] = {0}, fbd[3] = {0};
        fv[0] = -w->cornering_stiffness;
        fr[0] = -w->cornering_stiffness * w->x;
        fphi[1] = w->camber_stiffness * w->roll_camber;
        front f = {0};
        if (steered) {
            /* heading c delta, inclination s delta; the contact point's -t_n delta' */
            fdl[1] = w->cornering_stiffness * ce + w->camber_stiffness * se;
            fdld[0] = w->cornering_stiffness * tn;
            front_body(p, i, &f);
            if (L->ib >= 0) {
                /* the bent wheel: heading s beta, inclination -c beta, the contact point's
                   l_C beta' */
                fb[1] = w->cornering_stiffness * se - w->camber_stiffness * ce;
                fbd[0] = -w->cornering_stiffness * f.lC;
            }
        }
        if (w->steered && !st->present)
            fst[1] = w->cornering_stiffness;
        if (w->cambered) {
            fcb[1] = w->camber_stiffness;
            if (L->igc >= 0)
                fgc[1] = w->camber_stiffness;
        }
        /* rows receiving F_i: lateral, yaw (at x_i - t_p), steer (arm t_n + c t_p), bending
           (the lateral lever l_C - s t_p of the point t_p behind the contact) */
        const int rows[4] = {iv, ir, steered ? idld : -1, steered ? L->ibd : -1};
        const double fac[4] = {1.0, w->x - (steered ? tp : 0.0), -(tn + ce * tp), f.lC - se * tp};
        if (steered) {
            /* the normal load's moment on the axis leaning by gamma: F_z t_n gamma */
            const double fl = g->static_load[i] * tn;
            AA(0, idld, iphi) += fl * w->roll_camber;
            if (w->cambered && L->igc >= 0) AA(0, idld, L->igc) += fl;
            if (L->icb[i] >= 0) AB(0, idld, L->icb[i]) += fl;
        }
        const int fi = L->iF[i];
        if (fi >= 0) {
            /* sigma F' = u (C alpha + C_g gamma) - u F: the static coefficients one power up */
            AE(fi, fi) = st->relaxation_length;
            AA(1, fi, fi) = -1.0;
            for (int k = 0; k < 2; k++) {
                AA(k, fi, iv) += fv[k];
                AA(k, fi, ir) += fr[k];
                AA(k, fi, iphi) += fphi[k];
                if (idl >= 0) AA(k, fi, idl) += fdl[k];
                if (idld >= 0) AA(k, fi, idld) += fdld[k];
                if (L->ib >= 0) AA(k, fi, L->ib) += fb[k];
                if (L->ibd >= 0) AA(k, fi, L->ibd) += fbd[k];
                if (L->igc >= 0) AA(k, fi, L->igc) += fgc[k];
                if (L->icb[i] >= 0) AB(k, fi, L->icb[i]) += fcb[k];
            }
            for (int k = 0; k < 4; k++)
                if (rows[k] >= 0)
                    AA(0, rows[k], fi) += fac[k];
            continue;
        }
        for (int k = 0; k < 4; k++) {
            if (rows[k] < 0)
                continue;
            for (int pw = -1; pw <= 1; pw++) {
                AA(pw, rows[k], iv) += fac[k] * fv[pw + 1];
                AA(pw, rows[k], ir) += fac[k] * fr[pw + 1];
                AA(pw, rows[k], iphi) += fac[k] * fphi[pw + 1];
                if (idl >= 0) AA(pw, rows[k], idl) += fac[k] * fdl[pw + 1];
                if (idld >= 0) AA(pw, rows[k], idld) += fac[k] * fdld[pw + 1];
                if (L->ib >= 0) AA(pw, rows[k], L->ib) += fac[k] * fb[pw + 1];
                if (L->ibd >= 0) AA(pw, rows[k], L->ibd) += fac[k] * fbd[pw + 1];
                if (L->igc >= 0) AA(pw, rows[k], L->igc) += fac[k] * fgc[pw + 1];
                if (L->ist[i] >= 0) AB(pw, rows[k], L->ist[i]) += fac[k] * fst[pw + 1];
                if (L->icb[i] >= 0) AB(pw, rows[k], L->icb[i]) += fac[k] * fcb[pw + 1];
            }
        }
    }
}

/* The rigid-body, steering and tyre terms (8.1)-(8.6), the wheel body and the bending (8.7). */
static void assemble_handling(const trike_three_wheeler *p, const trike_tw_geometry *g, const layout *L, sys_t *s)
{
    const double ms = g->sprung_mass, hr = p->roll_arm;
    const int iv = L->iv, ir = L->ir, iphi = L->iphi, iphid = L->iphid;
    AA(0, iphi, iphid) = 1.0;
    /* (8.1) lateral */
    AE(iv, iv) = p->mass;
    AE(iv, iphid) = -ms * hr;
    AA(1, iv, L->ir) = -p->mass; /* -m u r */
    /* (8.2) yaw; the sprung CG sits x_s = -sum m_ui x_i / m_s ahead of the vehicle's (its
       lateral velocity v + x_s r - h_r phi') */
    AE(ir, ir) = p->yaw_inertia;
    AB(0, ir, L->iMz) = 1.0;
    AE(ir, iphid) += -ms * g->sprung_cg_x * hr;
    AE(iphid, ir) += -ms * g->sprung_cg_x * hr;
    /* (8.3) roll about the roll axis */
    AE(iphid, iphid) = p->roll_inertia + ms * hr * hr;
    AE(iphid, iv) = -ms * hr;
    AA(0, iphid, iphi) = ms * TRIKE_G_ACC * hr - p->roll_stiffness;
    AA(0, iphid, iphid) = -p->roll_damping;
    AA(1, iphid, ir) = ms * hr; /* m_s h_r u r */
    if (p->steering.present)
        assemble_steering(p, g, L, s);
    assemble_tyres(p, g, L, s);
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
    if (L->obend >= 0) AC(0, L->obend, L->ib) = 1.0;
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
            double cv, cphi, cz, cr, cdl, cb;
        } acc_row;
        acc_row rows[6];
        int nr = 0;
        /* the unsprung masses' own share, each at its wheel (x_i r' besides a_y); a steered
           wheel whose axis leans with the body carries lean of its inertial moment through
           the roll equation (8.7), and its relative motion e delta'' + b_W beta'' the rest */
        const double free_share = 1.0 - steer_lean(p);
        double M_ay = -(p->mass * p->cg_height - ms * hr), M_rd = 0.0, M_dd = 0.0, M_bd = 0.0;
        for (int i = 0; i < 3; i++) {
            const double mu = p->wheel[i].has_suspension ? p->wheel[i].suspension.unsprung_mass : 0.0;
            if (p->wheel[i].steered && L->idl >= 0) {
                front f;
                front_body(p, i, &f);
                M_ay += (1.0 - free_share) * f.mw * f.R;
                M_rd += -free_share * f.mw * f.R * p->wheel[i].x;
                M_dd += -free_share * f.mw * f.R * f.e;
                M_bd += -free_share * f.mw * f.R * f.bW;
            } else {
                M_rd += -mu * p->wheel[i].radius * p->wheel[i].x;
            }
        }
        const double M_phidd = ms * hr * g->roll_axis_height;
        rows[nr++] = (acc_row){L->oay, 0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
        if (L->ozacc >= 0) rows[nr++] = (acc_row){L->ozacc, 0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0};
        for (int i = 0; i < 3; i++)
            rows[nr++] = (acc_row){L->otf[i], 0, Sinv[i][2] * M_ay, Sinv[i][2] * M_phidd, 0.0,
                                   Sinv[i][2] * M_rd, Sinv[i][2] * M_dd, Sinv[i][2] * M_bd};
        if (L->igc >= 0)
            rows[nr++] = (acc_row){L->igc, 1, p->camber_control.gain_lateral_acc, 0.0, 0.0, 0.0, 0.0, 0.0};
        const double *X = ls.x;
#define XR(q, i, j) X[(size_t)(i) + (size_t)((q) * (n + m) + (j)) * n]
        for (int k = 0; k < nr; k++) {
            const acc_row *a = &rows[k];
            for (int q = 0; q < 3; q++)
                for (int j = 0; j < n + m; j++) {
                    double v = a->cv * XR(q, L->iv, j) + a->cphi * XR(q, L->iphid, j) +
                               (L->izd >= 0 ? a->cz * XR(q, L->izd, j) : 0.0) + a->cr * XR(q, L->ir, j) +
                               (L->idld >= 0 ? a->cdl * XR(q, L->idld, j) : 0.0) +
                               (L->ibd >= 0 ? a->cb * XR(q, L->ibd, j) : 0.0);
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
        const double Hu = spin_momentum(p);
        const double ce = cos(p->steering.caster), se = sin(p->steering.caster);
        const double tnFz = p->steering.trail * ce * steered_load(p, g);
        /* with bending the contact point moves l_C beta and the wheel's centre e delta + b_W beta:
           the load and the wheel's weight act there */
        double bFz = 0.0, dW = 0.0, bW = 0.0;
        for (int i = 0; i < 3 && L->idl >= 0; i++)
            if (p->wheel[i].steered) {
                front f;
                front_body(p, i, &f);
                bFz += f.lC * g->static_load[i];
                dW += f.mw * TRIKE_G_ACC * f.e;
                bW += f.mw * TRIKE_G_ACC * f.bW;
            }
        for (int i = 0; i < 3; i++) {
            AC(0, L->otf[i], L->iphi) += -Sinv[i][2] * p->roll_stiffness;
            AC(0, L->otf[i], L->iphid) += -Sinv[i][2] * p->roll_damping;
            if (L->idl >= 0 && free_share != 0.0) {
                const double f = Sinv[i][2] * free_share;
                AC(1, L->otf[i], L->ir) += -f * Hu;
                AC(1, L->otf[i], L->idld) += -f * Hu * ce;
                AC(0, L->otf[i], L->idl) += f * (tnFz + dW);
                if (L->ib >= 0) {
                    AC(1, L->otf[i], L->ibd) += -f * Hu * se;
                    AC(0, L->otf[i], L->ib) += f * (bW - bFz);
                }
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
    NAME(L->ib, "bending", "fork bending");
    NAME(L->ibd, "d_bending", "fork bending");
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
    if (rc == TRIKE_OK && L->obend >= 0) rc = add_name(outputs, &k, "%s", "bending");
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
                              const sys_t *s, trike_vehicle_data *vd)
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
    if (L->ib >= 0) vd->label_weight[L->ib] = 1.0;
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
    /* the mechanical velocities and their mass matrix (the rows of E they own) */
    const int vs[11] = {L->iv, L->ir, L->iphid, L->idld, L->idhd, L->ibd, L->izd, L->ithd, L->izud[0], L->izud[1],
                        L->izud[2]};
    const int vc[11] = {L->iv, L->ir, L->iphi, L->idl, L->idh, L->ib, L->iz, L->ith, L->izu[0], L->izu[1], L->izu[2]};
    const int vg[11] = {TRIKE_EG_YAW,   TRIKE_EG_YAW,    TRIKE_EG_ROLL,  TRIKE_EG_STEER,
                        TRIKE_EG_STEER, TRIKE_EG_BEND,   TRIKE_EG_BOUNCE, TRIKE_EG_PITCH,
                        TRIKE_EG_HOP,   TRIKE_EG_HOP + 1, TRIKE_EG_HOP + 2};
    vd->nvel = 0;
    for (int k = 0; k < 11; k++)
        if (vs[k] >= 0) {
            vd->vel_state[vd->nvel] = vs[k];
            vd->vel_coord[vd->nvel] = vc[k];
            vd->vel_group[vd->nvel++] = vg[k];
        }
    for (int a = 0; a < vd->nvel; a++)
        for (int b = 0; b < vd->nvel; b++)
            vd->vel_mass[a * vd->nvel + b] = AE(vd->vel_state[a], vd->vel_state[b]);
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
        set_label_weights(p, &g, &L, s, &vd);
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
        trike_model_set_param_ops(md, trike_vehicle_param_ops());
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
