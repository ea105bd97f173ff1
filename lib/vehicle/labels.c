/* Mode labels that follow the physics and stay put (trike/vehicle.h; theory.md 8.4).
 *
 * At the model's reference parameters each mode is named from its shape
 * (trike_model_mode_label), and modes that would share a name are numbered in the order of
 * |lambda|, so that distinct modes have distinct labels. A model built with changed
 * parameters (a --set override, a --vary value, a C caller's variant) inherits the labels of
 * its reference: the parameters move along the straight line p(t) = (1 - t) p_ref + t p,
 * t = 0..1, the eigenvalues at the speed u are tracked along it by optimal assignment on
 * their distance (bisecting a step until every eigenvalue is much nearer its match than any
 * other candidate), and each mode takes the label of the eigenvalue it came from. Where the
 * two parameter sets have different structures (a steering section on one only, a lag
 * present on one only), or a point on the line is not a valid vehicle, the labels are named
 * from the shapes. Only the qualifier that says what the eigenvalue is now (capsize versus a
 * stable real roll) follows the eigenvalue. */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/track.h"
#include "trike/modal.h"
#include "trike/vehicle.h"
#include "vehicle/kind.h"


/* a coordinate's amplitude in a mode, made comparable as an angle (theory.md 8.4) */
static double label_amp(const trike_vehicle_data *vd, const trike_mode *mode, int i)
{
    const double mag = cabs(mode->eigenvalue), s = cabs(mode->shape[i]);
    /* a weight that overflowed (1 / a cornering stiffness of 1e-320) made the amplitude and
       the dominance printed from it NaN (issue 29 item 8): an infinite weight on a nonzero
       amplitude is the largest amplitude there is, on a zero one none */
    const double a = !isfinite(vd->label_weight[i]) ? (s > 0.0 ? DBL_MAX : 0.0) : fmin(s * vd->label_weight[i], DBL_MAX);
    switch (vd->label_by_angle[i]) {
    case 1:
        return a / fmax(mag, 1e-6);
    case 2:
        return a / fmax(vd->label_uref, mag * vd->label_len);
    default:
        return a;
    }
}

/* coordinate i's amplitude as an angle, for trike_model_mode_shape */
static double amplitude(const trike_model *md, const trike_mode *mode, int i)
{
    return i < TRIKE_VEHICLE_MAX_LABELLED ? label_amp(trike_vehicle_data_of(md), mode, i) : 0.0;
}

/* each mechanical velocity's share of the mode's kinetic energy, Re(conj(w_k) (M w)_k) / w^H M w
   with w the velocities of the mode's shape; 0 when the mode has no kinetic energy */
static int energy_shares(const trike_vehicle_data *vd, const trike_mode *mode, double *share)
{
    const int n = vd->nvel;
    double complex w[TRIKE_VEHICLE_MAX_VEL];
    for (int k = 0; k < n; k++)
        w[k] = mode->shape[vd->vel_state[k]];
    double total = 0.0;
    for (int a = 0; a < n; a++) {
        double complex mw = 0.0;
        for (int b = 0; b < n; b++)
            mw += vd->vel_mass[a * n + b] * w[b];
        share[a] = creal(conj(w[a]) * mw);
        total += share[a];
    }
    if (!(total > 0.0) || !isfinite(total))
        return 0;
    for (int a = 0; a < n; a++)
        share[a] /= total;
    return 1;
}

/* the first-order state (tyre lag, camber actuator) that a mode's weighted amplitudes single
   out, or -1 where a mechanical coordinate does (then the kinetic energy names the mode) */
static int first_order_winner(const trike_model *md, const trike_mode *mode)
{
    const trike_vehicle_data *vd = trike_vehicle_data_of(md);
    const int nq = trike_model_ncoords(md);
    double best = -1.0;
    int k = 0;
    for (int i = 0; i < nq && i < TRIKE_VEHICLE_MAX_LABELLED; i++) {
        if (vd->label_weight[i] == 0.0)
            continue;
        double a = label_amp(vd, mode, i);
        if (a > best) {
            best = a;
            k = i;
        }
    }
    for (int v = 0; v < vd->nvel; v++)
        if (vd->vel_coord[v] == k)
            return -1;
    return k;
}

static void mode_label(const trike_model *md, const trike_mode *mode, char *buf, size_t size)
{
    const trike_vehicle_data *vd = trike_vehicle_data_of(md);
    const trike_names *labels = trike_model_labels(md);
    /* a first-order state names only a real mode (an oscillation has kinetic energy to go by) */
    const int fo = mode->oscillatory ? -1 : first_order_winner(md, mode);
    double share[TRIKE_VEHICLE_MAX_VEL], grp[TRIKE_EG_COUNT] = {0};
    if (fo >= 0 || !energy_shares(vd, mode, share)) {
        snprintf(buf, size, "%s", labels->name[fo >= 0 ? fo : 0]);
        return;
    }
    /* the coordinate with the largest share names the mode (the lateral velocity and the yaw
       rate are two coordinates of yaw/sideslip, not one) */
    int top = 0;
    for (int v = 0; v < vd->nvel; v++) {
        grp[vd->vel_group[v]] += share[v];
        if (share[v] > share[top])
            top = v;
    }
    int g = vd->vel_group[top];
    /* above the handling's frequencies (3 Hz) a mode in which the front assembly (steer,
       handlebar, bending) holds a quarter of the energy is the front assembly's, however much
       of the body it carries along (at speed the wobble drives the body's yaw and sideslip
       harder than it turns the fork) */
    const double front = grp[TRIKE_EG_STEER] + grp[TRIKE_EG_BEND];
    if (mode->oscillatory && mode->wd_hz >= 3.0 && front >= 0.25 && g != TRIKE_EG_STEER && g != TRIKE_EG_BEND)
        g = grp[TRIKE_EG_BEND] > grp[TRIKE_EG_STEER] ? TRIKE_EG_BEND : TRIKE_EG_STEER;
    const int osc = mode->oscillatory, unstable = creal(mode->eigenvalue) > 0.0;
    const trike_three_wheeler *tw = &vd->tw;
    if (g >= TRIKE_EG_HOP) {
        /* two wheels hopping together (a symmetric pair): name both, as written, in the order
           of the file, and the phase, so that the label does not flip between them */
        const int a = g - TRIKE_EG_HOP;
        for (int b = 0; b < 3; b++) {
            if (b == a || !(grp[TRIKE_EG_HOP + b] >= 0.9 * grp[g]))
                continue;
            const int lo = a < b ? a : b, hi = a < b ? b : a;
            double complex za = 0.0, zb = 0.0;
            for (int v = 0; v < vd->nvel; v++) {
                if (vd->vel_group[v] == TRIKE_EG_HOP + lo) za = mode->shape[vd->vel_state[v]];
                if (vd->vel_group[v] == TRIKE_EG_HOP + hi) zb = mode->shape[vd->vel_state[v]];
            }
            snprintf(buf, size, "wheel hop %s+%s (%s)", tw->wheel[lo].name, tw->wheel[hi].name,
                     creal(za * conj(zb)) >= 0.0 ? "in phase" : "anti-phase");
            return;
        }
        snprintf(buf, size, "wheel hop %s", tw->wheel[a].name);
        return;
    }
    /* a flexible column: the fork against the handlebar is the column's torsion */
    const int ist = vd->label_steer, ihb = vd->label_handlebar;
    if (g == TRIKE_EG_STEER && ist >= 0 && ihb >= 0 && creal(mode->shape[ist] * conj(mode->shape[ihb])) < 0.0) {
        snprintf(buf, size, "%s", "column torsion");
        return;
    }
    const char *l;
    switch (g) {
    case TRIKE_EG_STEER:
        /* the steer's oscillation is the wobble, its slow form (below 3 Hz, bicycle-like with
           the roll) the weave; a real steer mode is the castering of the fork */
        l = !osc ? "castering" : mode->wd_hz < 3.0 ? "weave" : "wobble";
        break;
    case TRIKE_EG_ROLL:
        l = !osc ? (unstable ? "capsize" : "roll (real)")
            : mode->wd_hz < 3.0 && grp[TRIKE_EG_STEER] >= 0.2 ? "weave"
                                                              : "roll";
        break;
    case TRIKE_EG_BEND:
        l = "fork bending";
        break;
    case TRIKE_EG_BOUNCE:
        l = "bounce";
        break;
    case TRIKE_EG_PITCH:
        l = "pitch";
        break;
    default:
        l = "yaw/sideslip";
        break;
    }
    snprintf(buf, size, "%s", l);
}

/* the coordinates holding the most of the mode's kinetic energy, relative to the largest (the
   first-order states by their weighted amplitudes where one of them names the mode) */
static int mode_dominant(const trike_model *md, const trike_mode *mode, int *idx, double *amp, int max)
{
    const trike_vehicle_data *vd = trike_vehicle_data_of(md);
    double share[TRIKE_VEHICLE_MAX_VEL], a[TRIKE_VEHICLE_MAX_LABELLED] = {0};
    const int nq = trike_model_ncoords(md);
    const int n = nq < TRIKE_VEHICLE_MAX_LABELLED ? nq : TRIKE_VEHICLE_MAX_LABELLED;
    if ((mode->oscillatory || first_order_winner(md, mode) < 0) && energy_shares(vd, mode, share)) {
        for (int v = 0; v < vd->nvel; v++)
            if (vd->vel_coord[v] < n)
                a[vd->vel_coord[v]] = fmax(share[v], 0.0);
    } else {
        for (int i = 0; i < n; i++)
            a[i] = label_amp(vd, mode, i);
    }
    double big = 0.0;
    for (int i = 0; i < n; i++)
        big = fmax(big, a[i]);
    int k = 0;
    while (k < max && big > 0.0) {
        int best = -1;
        for (int i = 0; i < n; i++) {
            int taken = 0;
            for (int q = 0; q < k; q++)
                taken |= idx[q] == i;
            if (!taken && a[i] >= TRIKE_MODE_DOMINANT_RATIO * big && (best < 0 || a[i] > a[best]))
                best = i;
        }
        if (best < 0)
            break;
        idx[k] = best;
        amp[k++] = a[best] / big;
    }
    return k;
}

/* names from the shapes, numbered where they repeat (|lambda| order: modes arrive sorted) */
static void label_direct(const trike_model *md, const trike_modes *modes, trike_label *labels)
{
    for (int k = 0; k < modes->count; k++)
        trike_model_mode_label(md, &modes->mode[k], labels[k], sizeof labels[k]);
    const trike_vehicle_data *vd = trike_vehicle_data_of(md);
    if (!vd || !vd->has_label_weights)
        return;
    trike_labels_number(labels, modes->count);
}

/* the two parameter sets differ only in their numbers: the same states, inputs, names */
static int same_structure(const trike_three_wheeler *a, const trike_three_wheeler *b)
{
    const trike_tw_steering *sa = &a->steering, *sb = &b->steering;
    if (sa->present != sb->present || a->camber_control.present != b->camber_control.present ||
        (sa->relaxation_length > 0) != (sb->relaxation_length > 0) ||
        (sa->column_stiffness > 0) != (sb->column_stiffness > 0) || (a->sprung_mass > 0) != (b->sprung_mass > 0) ||
        sa->bending.present != sb->bending.present || (sa->bending.mass < 0) != (sb->bending.mass < 0) ||
        (sa->bending.diametral_inertia < 0) != (sb->bending.diametral_inertia < 0))
        return 0;
    for (int i = 0; i < TRIKE_TW_WHEELS; i++) {
        const trike_tw_wheel *wa = &a->wheel[i], *wb = &b->wheel[i];
        if (strcmp(wa->name, wb->name) || wa->steered != wb->steered || wa->cambered != wb->cambered ||
            wa->has_suspension != wb->has_suspension)
            return 0;
    }
    return 1;
}

static double lerp(double a, double b, double t) { return a + t * (b - a); }

/* The path's parameter s(t): the straight line p_ref + s (p - p_ref), every number on it (so
   that the builder's linear constraints hold at every point: mass = sprung mass + the unsprung
   ones), with s(t) = (r^t - 1) / (r - 1) for r the largest ratio p / p_ref of one number whose
   ends have one sign and lie more than a factor GEOMETRIC apart: that number moves
   geometrically, p_ref r^t. A steering damping of 1e20 against 0.5 on the plain line put every
   change below t = 1e-19 and bisected each step to its depth, for seconds a speed (issue 29
   item 16); moving that number alone geometrically broke the constraints (a review). L = ln r,
   0 for the plain line; exactly 0 and 1 at the ends. */
#define GEOMETRIC 16.0
static double path_s(double t, double L)
{
    if (t == 0.0 || t == 1.0 || L == 0.0)
        return t;
    /* (e^(tL) - 1) / (e^L - 1), written so that neither overflows for a huge |L| */
    return L > 0.0 ? exp((t - 1.0) * L) * (expm1(-t * L) / expm1(-L)) : expm1(t * L) / expm1(L);
}

static void widest(double a, double b, double *L)
{
    const double r = b / a;
    if (a != 0.0 && isfinite(r) && r > 0.0 && (r > GEOMETRIC || r < 1.0 / GEOMETRIC)) {
        const double l = log(fabs(b)) - log(fabs(a));
        if (fabs(l) > fabs(*L))
            *L = l;
    }
}

/* every number of the parameter sets, f applied to the pair (a's, b's) */
#define TW_NUMBERS(F)                                                                                   \
    F(mass); F(sprung_mass); F(yaw_inertia); F(roll_inertia); F(pitch_inertia); F(cg_height); F(roll_arm); \
    F(roll_stiffness); F(roll_damping);                                                                  \
    for (int i = 0; i < TRIKE_TW_WHEELS; i++) {                                                         \
        F(wheel[i].x); F(wheel[i].y); F(wheel[i].cornering_stiffness); F(wheel[i].camber_stiffness);     \
        F(wheel[i].roll_camber); F(wheel[i].radius); F(wheel[i].suspension.stiffness);                   \
        F(wheel[i].suspension.damping); F(wheel[i].suspension.unsprung_mass);                            \
        F(wheel[i].suspension.tyre_stiffness);                                                           \
    }                                                                                                    \
    F(steering.inertia); F(steering.damping); F(steering.caster); F(steering.trail);                     \
    F(steering.pneumatic_trail); F(steering.relaxation_length); F(steering.column_stiffness);            \
    F(steering.handlebar_inertia); F(steering.rider_stiffness); F(steering.rider_damping);               \
    F(steering.wheel_spin_inertia); F(steering.wheel_radius); F(steering.bending.stiffness);             \
    F(steering.bending.damping); F(steering.bending.axis_height); F(steering.bending.mass);              \
    F(steering.bending.diametral_inertia); F(camber_control.gain_lateral_acc);                          \
    F(camber_control.gain_roll); F(camber_control.gain_yaw_rate); F(camber_control.time_constant)

/* L of the path from a to b (path_s) */
static double path_log_ratio(const trike_three_wheeler *a, const trike_three_wheeler *b)
{
    double L = 0.0;
#define W(f) widest(a->f, b->f, &L)
    TW_NUMBERS(W);
#undef W
    return L;
}

/* p(t) on the path between the reference a and the target b (every number on the line at s(t)) */
static void on_line(const trike_three_wheeler *a, const trike_three_wheeler *b, double t, double L,
                    trike_three_wheeler *p)
{
    *p = *b;
    p->speed = a->speed; /* the labels' reference speed stays the reference's */
    const double s = path_s(t, L);
#define P(f) p->f = t == 1.0 ? b->f : lerp(a->f, b->f, s)
    TW_NUMBERS(P);
#undef P
}

typedef struct line {
    const trike_three_wheeler *a, *b;
    double u, L; /* L: the path's log ratio (path_s) */
    int n;
    trike_modal_ws *ws;
    trike_modes modes;
    trike_model **keep; /* the model at t = 0 is kept here (the reference's shapes name it) */
} line;

/* all n eigenvalues at p(t), pairs as (lambda, conj lambda); model kept for t = 0 */
static int eigenvalues_at(void *ctx, double t, double complex *eig)
{
    line *l = ctx;
    trike_three_wheeler p;
    on_line(l->a, l->b, t, l->L, &p);
    trike_model *m;
    trike_eval *ev = NULL;
    const trike_ss *sys;
    int rc = trike_model_from_three_wheeler(&p, &m, NULL);
    if (rc != TRIKE_OK)
        return rc;
    trike_model **keep = t == 0.0 ? l->keep : NULL;
    rc = trike_eval_alloc(m, &ev);
    if (rc == TRIKE_OK) rc = trike_eval_at(ev, l->u, &sys, NULL);
    if (rc == TRIKE_OK && sys->n != l->n) rc = TRIKE_EDIM;
    if (rc == TRIKE_OK) rc = trike_modal(&sys->A, keep ? TRIKE_MODAL_FULL : TRIKE_MODAL_VALUES_ONLY, &l->modes, l->ws);
    for (int k = 0, j = 0; rc == TRIKE_OK && k < l->modes.count; k++) {
        eig[j++] = l->modes.mode[k].eigenvalue;
        if (l->modes.mode[k].oscillatory)
            eig[j++] = conj(l->modes.mode[k].eigenvalue);
    }
    trike_eval_free(ev);
    if (keep && rc == TRIKE_OK)
        *keep = m;
    else
        trike_model_free(m);
    return rc;
}

/* the qualifier follows the eigenvalue: a roll mode is "roll" while oscillatory, "roll (real)"
   when real and stable, "capsize" when real and unstable (a number suffix stays) */
static void requalify(const trike_mode *m, trike_label label)
{
    static const char *const forms[3] = {"roll (real)", "capsize", "roll"};
    for (int f = 0; f < 3; f++) {
        const size_t n = strlen(forms[f]);
        if (strncmp(label, forms[f], n) || (label[n] != '\0' && label[n] != ' '))
            continue;
        const char *now = m->oscillatory ? "roll" : creal(m->eigenvalue) > 0.0 ? "capsize" : "roll (real)";
        char tmp[TRIKE_LABEL_SIZE];
        snprintf(tmp, sizeof tmp, "%s%.8s", now, label + n);
        snprintf(label, TRIKE_LABEL_SIZE, "%s", tmp);
        return;
    }
}

static int label_tracked(const trike_model *md, double u, const trike_modes *modes, trike_label *labels)
{
    const trike_vehicle_data *vd = trike_vehicle_data_of(md);
    trike_three_wheeler a = vd->tw_ref, b = vd->tw;
    const int n = trike_model_nstates(md);
    trike_model *m0 = NULL;
    line l = {&a, &b, u, path_log_ratio(&a, &b), n, NULL, {0}, &m0};
    trike_track_ws tw = {0};
    trike_label *lab_ref = malloc((size_t)n * sizeof *lab_ref);
    double complex *e = malloc((size_t)n * sizeof *e);
    int *lab = malloc((size_t)n * sizeof *lab);
    int rc = e && lab && lab_ref ? TRIKE_OK : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_track_ws_alloc(&tw, n);
    if (rc == TRIKE_OK) rc = trike_modal_ws_alloc(&l.ws, n);
    if (rc == TRIKE_OK) rc = trike_modes_alloc(&l.modes, n, n);
    if (rc == TRIKE_OK) rc = eigenvalues_at(&l, 0.0, e);
    if (rc == TRIKE_OK) {
        /* the reference's labels, one per eigenvalue */
        label_direct(m0, &l.modes, lab_ref);
        for (int k = 0, j = 0; k < l.modes.count; k++) {
            lab[j++] = k;
            if (l.modes.mode[k].oscillatory)
                lab[j++] = k;
        }
        rc = trike_track(eigenvalues_at, &l, &tw, 8, e, lab);
    }
    /* the caller's modes are the model's own: each takes the label of its nearest eigenvalue */
    if (rc == TRIKE_OK)
        trike_track_assign(modes, e, lab, n, lab_ref, labels);
    for (int k = 0; rc == TRIKE_OK && k < modes->count; k++)
        requalify(&modes->mode[k], labels[k]);
    trike_model_free(m0);
    trike_modes_free(&l.modes);
    trike_modal_ws_free(l.ws);
    trike_track_ws_free(&tw);
    free(e);
    free(lab);
    free(lab_ref);
    return rc;
}

static int label_modes(const trike_model *md, double u, const trike_modes *modes, trike_label *labels)
{
    const trike_vehicle_data *vd = trike_vehicle_data_of(md);
    int tracked = trike_model_kind(md) == TRIKE_KIND_THREE_WHEELER && vd->has_ref &&
                  same_structure(&vd->tw_ref, &vd->tw) && memcmp(&vd->tw_ref, &vd->tw, sizeof vd->tw) != 0;
    for (int k = 0; tracked && k < modes->count; k++)
        tracked = modes->mode[k].shape != NULL;
    if (tracked) {
        int rc = label_tracked(md, u, modes, labels);
        if (rc != TRIKE_ENOMEM && rc != TRIKE_OK)
            tracked = 0; /* a point on the line is no vehicle: name from the shapes */
        else if (rc == TRIKE_ENOMEM)
            return rc;
    }
    if (!tracked)
        label_direct(md, modes, labels);
    return TRIKE_OK;
}

static void requalify_op(const trike_model *md, const trike_mode *m, trike_label label)
{
    (void)md;
    requalify(m, label);
}

static const trike_model_ops weighted = {mode_label, amplitude, mode_dominant, label_modes, requalify_op};
static const trike_model_ops unweighted = {NULL, NULL, NULL, label_modes, requalify_op};

const trike_model_ops *trike_vehicle_ops(const trike_vehicle_data *vd)
{
    return vd->has_label_weights ? &weighted : &unweighted;
}
