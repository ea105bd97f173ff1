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
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "linalg/assign.h"
#include "trike/modal.h"
#include "trike/vehicle.h"
#include "vehicle/kind.h"

#define MAX_DEPTH 12  /* bisections of one step of the line */
#define FIRST_STEPS 8 /* steps the line starts with */

/* a coordinate's amplitude in a mode, made comparable as an angle (theory.md 8.4) */
static double label_amp(const trike_vehicle_data *vd, const trike_mode *mode, int i)
{
    const double mag = cabs(mode->eigenvalue), a = cabs(mode->shape[i]) * vd->label_weight[i];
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

static void mode_label(const trike_model *md, const trike_mode *mode, char *buf, size_t size)
{
    const trike_vehicle_data *vd = trike_vehicle_data_of(md);
    const trike_names *labels = trike_model_labels(md);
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
    const char *l = labels->name[k];
    /* two wheels hopping together (a symmetric pair): name both, as written, in the order of
       the file, and the phase, so that the label does not flip between them with rounding */
    if (!strncmp(l, "wheel hop ", 10)) {
        for (int j = 0; j < nq && j < TRIKE_VEHICLE_MAX_LABELLED; j++) {
            if (j == k || vd->label_weight[j] == 0.0 || strncmp(labels->name[j], "wheel hop ", 10) ||
                !strcmp(labels->name[j], l) || label_amp(vd, mode, j) < 0.9 * best)
                continue;
            const int a = j < k ? j : k, b = j < k ? k : j;
            double complex ph = mode->shape[k] * conj(mode->shape[j]);
            snprintf(buf, size, "wheel hop %s+%s (%s)", labels->name[a] + 10, labels->name[b] + 10,
                     creal(ph) >= 0.0 ? "in phase" : "anti-phase");
            return;
        }
    }
    const int unstable = creal(mode->eigenvalue) > 0.0;
    /* a flexible column: the fork against the handlebar is the column's torsion, the two
       turning together the wobble (theory.md 8.4) */
    const int ist = vd->label_steer, ihb = vd->label_handlebar;
    if (!strcmp(l, "wobble") && ist >= 0 && ihb >= 0 &&
        creal(mode->shape[ist] * conj(mode->shape[ihb])) < 0.0) {
        snprintf(buf, size, "%s", "column torsion");
        return;
    }
    if (!strcmp(l, "wobble") && mode->wd_hz < 3.0)
        l = mode->oscillatory ? "weave" : "steer";
    else if (!strcmp(l, "roll") && !mode->oscillatory)
        l = unstable ? "capsize" : "roll (real)";
    snprintf(buf, size, "%s", l);
}

static int mode_dominant(const trike_model *md, const trike_mode *mode, int *idx, double *amp, int max)
{
    const trike_vehicle_data *vd = trike_vehicle_data_of(md);
    double big = 0.0;
    const int nq = trike_model_ncoords(md);
    const int n = nq < TRIKE_VEHICLE_MAX_LABELLED ? nq : TRIKE_VEHICLE_MAX_LABELLED;
    double a[TRIKE_VEHICLE_MAX_LABELLED];
    for (int i = 0; i < n; i++) {
        a[i] = label_amp(vd, mode, i);
        big = fmax(big, a[i]);
    }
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
    for (int k = modes->count - 1; k > 0; k--) {
        int same = 1;
        for (int q = 0; q < k; q++)
            same += !strcmp(labels[q], labels[k]);
        if (same > 1) {
            char num[8];
            snprintf(num, sizeof num, " %d", same % 1000);
            size_t len = strlen(labels[k]);
            if (len > TRIKE_LABEL_SIZE - 1 - strlen(num))
                len = TRIKE_LABEL_SIZE - 1 - strlen(num);
            memcpy(labels[k] + len, num, strlen(num) + 1);
        }
    }
}

/* the two parameter sets differ only in their numbers: the same states, inputs, names */
static int same_structure(const trike_three_wheeler *a, const trike_three_wheeler *b)
{
    const trike_tw_steering *sa = &a->steering, *sb = &b->steering;
    if (sa->present != sb->present || a->camber_control.present != b->camber_control.present ||
        (sa->relaxation_length > 0) != (sb->relaxation_length > 0) ||
        (sa->column_stiffness > 0) != (sb->column_stiffness > 0) || (a->sprung_mass > 0) != (b->sprung_mass > 0))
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

/* p(t) on the line between the reference a and the target b (every number interpolated) */
static void on_line(const trike_three_wheeler *a, const trike_three_wheeler *b, double t, trike_three_wheeler *p)
{
    *p = *b;
    p->speed = a->speed; /* the labels' reference speed stays the reference's */
#define L(f) p->f = lerp(a->f, b->f, t)
    L(mass); L(sprung_mass); L(yaw_inertia); L(roll_inertia); L(pitch_inertia); L(cg_height); L(roll_arm);
    L(roll_stiffness); L(roll_damping);
    for (int i = 0; i < TRIKE_TW_WHEELS; i++) {
        L(wheel[i].x); L(wheel[i].y); L(wheel[i].cornering_stiffness); L(wheel[i].camber_stiffness);
        L(wheel[i].roll_camber); L(wheel[i].radius); L(wheel[i].suspension.stiffness);
        L(wheel[i].suspension.damping); L(wheel[i].suspension.unsprung_mass); L(wheel[i].suspension.tyre_stiffness);
    }
    L(steering.inertia); L(steering.damping); L(steering.caster); L(steering.trail); L(steering.pneumatic_trail);
    L(steering.relaxation_length); L(steering.column_stiffness); L(steering.handlebar_inertia);
    L(steering.rider_stiffness); L(steering.rider_damping); L(steering.wheel_spin_inertia);
    L(steering.wheel_radius);
    L(camber_control.gain_lateral_acc); L(camber_control.gain_roll); L(camber_control.gain_yaw_rate);
    L(camber_control.time_constant);
#undef L
}

typedef struct line {
    const trike_three_wheeler *a, *b;
    double u;
    int n;
    trike_modal_ws *ws;
    trike_modes modes;
    double *cost, *wd;
    int *perm, *wi;
} line;

/* all n eigenvalues at p(t), pairs as (lambda, conj lambda); model kept for t = 0 */
static int eigenvalues_at(line *l, double t, double complex *eig, trike_model **keep)
{
    trike_three_wheeler p;
    on_line(l->a, l->b, t, &p);
    trike_model *m;
    trike_eval *ev = NULL;
    const trike_ss *sys;
    int rc = trike_model_from_three_wheeler(&p, &m, NULL);
    if (rc != TRIKE_OK)
        return rc;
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

/* carries the eigenvalue labels (indices into the reference's modes) from e0 at t0 to t1 */
static int follow(line *l, double t0, const double complex *e0, int *lab0, double t1, double complex *e1,
                  int *lab1, int depth)
{
    const int n = l->n;
    int rc = eigenvalues_at(l, t1, e1, NULL);
    if (rc != TRIKE_OK)
        return rc;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            l->cost[(size_t)i * n + j] = cabs(e0[i] - e1[j]);
    trike_assign(l->cost, n, l->perm, l->wd, l->wi);
    /* accepted when each eigenvalue moved less than a third of the way to any other */
    int clear = 1;
    for (int i = 0; i < n && clear; i++) {
        const double d = l->cost[(size_t)i * n + l->perm[i]];
        for (int j = 0; j < n && clear; j++)
            if (j != l->perm[i] && e1[j] != e1[l->perm[i]] && !(3.0 * d < cabs(e0[i] - e1[j])))
                clear = 0;
    }
    if (clear || depth >= MAX_DEPTH) {
        for (int i = 0; i < n; i++)
            lab1[l->perm[i]] = lab0[i];
        return TRIKE_OK;
    }
    double complex *em = malloc((size_t)n * sizeof *em);
    int *labm = malloc((size_t)n * sizeof *labm);
    const double tm = 0.5 * (t0 + t1);
    rc = em && labm ? follow(l, t0, e0, lab0, tm, em, labm, depth + 1) : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = follow(l, tm, em, labm, t1, e1, lab1, depth + 1);
    free(em);
    free(labm);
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
    line l = {&a, &b, u, n, NULL, {0}, NULL, NULL, NULL, NULL};
    trike_model *m0 = NULL;
    trike_label *lab_ref = NULL;
    double complex *e0 = malloc((size_t)n * sizeof *e0), *e1 = malloc((size_t)n * sizeof *e1);
    int *i0 = malloc((size_t)n * sizeof *i0), *i1 = malloc((size_t)n * sizeof *i1);
    l.cost = malloc((size_t)n * n * sizeof *l.cost);
    l.wd = malloc(4 * (size_t)(n + 1) * sizeof *l.wd);
    l.perm = malloc((size_t)n * sizeof *l.perm);
    l.wi = malloc(3 * (size_t)(n + 1) * sizeof *l.wi);
    lab_ref = malloc((size_t)n * sizeof *lab_ref);
    int rc = e0 && e1 && i0 && i1 && l.cost && l.wd && l.perm && l.wi && lab_ref ? TRIKE_OK : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_modal_ws_alloc(&l.ws, n);
    if (rc == TRIKE_OK) rc = trike_modes_alloc(&l.modes, n, n);
    if (rc == TRIKE_OK) rc = eigenvalues_at(&l, 0.0, e0, &m0);
    if (rc == TRIKE_OK) {
        /* the reference's labels, one per eigenvalue */
        label_direct(m0, &l.modes, lab_ref);
        for (int k = 0, j = 0; k < l.modes.count; k++) {
            i0[j++] = k;
            if (l.modes.mode[k].oscillatory)
                i0[j++] = k;
        }
        for (int s = 0; rc == TRIKE_OK && s < FIRST_STEPS; s++) {
            rc = follow(&l, (double)s / FIRST_STEPS, e0, i0, (double)(s + 1) / FIRST_STEPS, e1, i1, 0);
            memcpy(e0, e1, (size_t)n * sizeof *e0);
            memcpy(i0, i1, (size_t)n * sizeof *i0);
        }
    }
    /* the caller's modes are the model's own: each takes the label of its nearest eigenvalue */
    for (int k = 0; rc == TRIKE_OK && k < modes->count; k++) {
        int best = 0;
        for (int j = 1; j < n; j++)
            if (cabs(e0[j] - modes->mode[k].eigenvalue) < cabs(e0[best] - modes->mode[k].eigenvalue))
                best = j;
        snprintf(labels[k], sizeof labels[k], "%s", lab_ref[i0[best]]);
        requalify(&modes->mode[k], labels[k]);
    }
    trike_model_free(m0);
    trike_modes_free(&l.modes);
    trike_modal_ws_free(l.ws);
    free(e0);
    free(e1);
    free(i0);
    free(i1);
    free(l.cost);
    free(l.wd);
    free(l.perm);
    free(l.wi);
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

static const trike_model_ops weighted = {mode_label, amplitude, mode_dominant, label_modes};
static const trike_model_ops unweighted = {NULL, NULL, NULL, label_modes};

const trike_model_ops *trike_vehicle_ops(const trike_vehicle_data *vd)
{
    return vd->has_label_weights ? &weighted : &unweighted;
}
