/* kind: quarter_car (seed eqs. 1-6; theory.md section 7).
 *
 * Sprung mass m_s at z_s on a suspension spring k and damper c, unsprung mass m_u at z_u on a
 * tyre of stiffness k_t and damping c_t over the road height r (z up, from static equilibrium):
 *     m_s z_s'' = -k (z_s - z_u) - c (z_s' - z_u')
 *     m_u z_u'' =  k (z_s - z_u) + c (z_s' - z_u') - k_t (z_u - r) - c_t (z_u' - r')
 * i.e. M q'' + C q' + K q = F r + G r' with q = [z_s, z_u]. The road rate r' is removed by
 * the state x = [q; q' - M^-1 G r] (theory.md eq. 7.2), giving a proper state space with the
 * road height as the only input:
 *     A = [0 I; -M^-1 K, -M^-1 C],   B = [M^-1 G; M^-1 (F - C M^-1 G)].
 * With c_t = 0 (the default) the fourth state is z_u'. Outputs: body and wheel displacement,
 * body acceleration z_s'' (a row of A x + B r, exact since G has no body component),
 * suspension travel z_s - z_u, tyre deflection z_u - r and the tyre's spring force
 * k_t (r - z_u) (its damping part needs r' and is left out).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "vehicle/kind.h"
#include "trike/vehicle.h"

void trike_quarter_car_init(trike_quarter_car *p)
{
    memset(p, 0, sizeof *p);
    p->speed = -1.0;
}

static int set_names(trike_names *n, int count, const char *const *names)
{
    int rc = trike_names_alloc(n, count, "");
    for (int i = 0; rc == TRIKE_OK && i < count; i++)
        rc = trike_names_set(n, i, names[i]);
    return rc;
}

/* each parameter finite and > 0 (positive) or >= 0; the message names it */
static int validate(const trike_quarter_car *p, trike_model *md, trike_diag *diag)
{
    static const char *const key[6] = {"sprung_mass", "unsprung_mass", "spring_stiffness", "damping",
                                       "tyre_stiffness", "tyre_damping"};
    static const char *const unit[6] = {"kg", "kg", "N/m", "N s/m", "N/m", "N s/m"};
    static const int positive[6] = {1, 1, 1, 0, 1, 0};
    const double v[6] = {p->sprung_mass, p->unsprung_mass, p->spring_stiffness, p->damping, p->tyre_stiffness,
                         p->tyre_damping};
    for (int i = 0; i < 6; i++)
        if (!isfinite(v[i]) || (positive[i] ? !(v[i] > 0.0) : !(v[i] >= 0.0))) {
            trike_model_set_err_key(md, key[i]);
            if (diag)
                snprintf(diag->message, sizeof diag->message, "%s must be %s (%s), got %g", key[i],
                         positive[i] ? "> 0" : ">= 0", unit[i], v[i]);
            return TRIKE_EMODEL;
        }
    return TRIKE_OK;
}

int trike_vehicle_build_quarter_car(const trike_quarter_car *p, trike_model *md, trike_diag *diag)
{
    trike_model_set_err_key(md, "");
    int rc = validate(p, md, diag);
    if (rc != TRIKE_OK)
        return rc;
    trike_model_set_kind(md, TRIKE_KIND_QUARTER_CAR);
    if (p->name[0])
        trike_model_set_name(md, p->name);
    if (p->speed >= 0.0)
        trike_model_set_speed(md, p->speed);
    const double ms = p->sprung_mass, mu = p->unsprung_mass, k = p->spring_stiffness, c = p->damping,
                 kt = p->tyre_stiffness, ct = p->tyre_damping;
    const int n = 4, m = 1, np = 6;
    trike_model_set_dims(md, n, m, np, 2, 0);
    trike_model_set_nmat(md, 4);
    static const char *const mn[4] = {"A", "B", "C", "D"};
    const int rows[4] = {n, n, np, np}, cols[4] = {n, m, n, m};
    trike_mat *T[4];
    for (int i = 0; i < 4 && rc == TRIKE_OK; i++) {
        trike_spmat *slot = trike_model_slot(md, i, mn[i]);
        trike_model_slot_given(md, i, 0, 0);
        slot->rows = rows[i];
        slot->cols = cols[i];
        rc = trike_spmat_term(slot, 0, &T[i]);
    }
    if (rc != TRIKE_OK)
        return rc;
    trike_mat *A = T[0], *B = T[1], *C = T[2], *D = T[3];
    /* M = diag(ms, mu); K = [k -k; -k k + kt]; C = [c -c; -c c + ct]; F = [0; kt]; G = [0; ct] */
    const double g2 = ct / mu; /* (M^-1 G)_wheel */
    TRIKE_MAT_AT(*A, 0, 2) = 1.0;
    TRIKE_MAT_AT(*A, 1, 3) = 1.0;
    TRIKE_MAT_AT(*A, 2, 0) = -k / ms;
    TRIKE_MAT_AT(*A, 2, 1) = k / ms;
    TRIKE_MAT_AT(*A, 2, 2) = -c / ms;
    TRIKE_MAT_AT(*A, 2, 3) = c / ms;
    TRIKE_MAT_AT(*A, 3, 0) = k / mu;
    TRIKE_MAT_AT(*A, 3, 1) = -(k + kt) / mu;
    TRIKE_MAT_AT(*A, 3, 2) = c / mu;
    TRIKE_MAT_AT(*A, 3, 3) = -(c + ct) / mu;
    /* B = [M^-1 G; M^-1 (F - C M^-1 G)] */
    TRIKE_MAT_AT(*B, 1, 0) = g2;
    TRIKE_MAT_AT(*B, 2, 0) = -(-c * g2) / ms;         /* body row: 0 - C_12 g2 */
    TRIKE_MAT_AT(*B, 3, 0) = (kt - (c + ct) * g2) / mu;
    /* outputs */
    TRIKE_MAT_AT(*C, 0, 0) = 1.0;                          /* body */
    TRIKE_MAT_AT(*C, 1, 1) = 1.0;                          /* wheel */
    for (int j = 0; j < n; j++)                            /* body_acc = row 2 of A x + B r */
        TRIKE_MAT_AT(*C, 2, j) = TRIKE_MAT_AT(*A, 2, j);
    TRIKE_MAT_AT(*D, 2, 0) = TRIKE_MAT_AT(*B, 2, 0);
    TRIKE_MAT_AT(*C, 3, 0) = 1.0;                          /* travel = z_s - z_u */
    TRIKE_MAT_AT(*C, 3, 1) = -1.0;
    TRIKE_MAT_AT(*C, 4, 1) = 1.0;                          /* tyre deflection = z_u - r */
    TRIKE_MAT_AT(*D, 4, 0) = -1.0;
    TRIKE_MAT_AT(*C, 5, 1) = -kt;                          /* tyre spring force k_t (r - z_u) */
    TRIKE_MAT_AT(*D, 5, 0) = kt;
    static const char *const st[] = {"body", "wheel", "d_body", "d_wheel"};
    static const char *const in[] = {"road"};
    static const char *const out[] = {"body", "wheel", "body_acc", "travel", "tyre_deflection", "tyre_force"};
    static const char *const co[] = {"body", "wheel"};
    static const char *const lb[] = {"bounce", "wheel hop"};
    rc = set_names(trike_model_names_of(md, TRIKE_MODEL_STATES), n, st);
    if (rc == TRIKE_OK) rc = set_names(trike_model_names_of(md, TRIKE_MODEL_INPUTS), m, in);
    if (rc == TRIKE_OK) rc = set_names(trike_model_names_of(md, TRIKE_MODEL_OUTPUTS), np, out);
    if (rc == TRIKE_OK) rc = set_names(trike_model_names_of(md, TRIKE_MODEL_COORDS), 2, co);
    if (rc == TRIKE_OK) rc = set_names(trike_model_names_of(md, TRIKE_MODEL_LABELS), 2, lb);
    if (rc != TRIKE_OK)
        return rc;
    static const char *const pn[] = {"sprung_mass [kg]", "unsprung_mass [kg]", "spring_stiffness [N/m]",
                                     "damping [N s/m]", "tyre_stiffness [N/m]", "tyre_damping [N s/m]"};
    const double pv[] = {ms, mu, k, c, kt, ct};
    trike_model_set_params(md, 6, pn, pv);
    trike_vehicle_data vd;
    memset(&vd, 0, sizeof vd);
    vd.qc = *p;
    rc = trike_model_set_kind_data(md, NULL, &vd, sizeof vd);
    trike_model_set_param_ops(md, trike_vehicle_param_ops());
    if (rc != TRIKE_OK && diag)
        snprintf(diag->message, sizeof diag->message, "%s", "out of memory");
    return rc;
}

const trike_quarter_car *trike_model_quarter_car(const trike_model *md)
{
    const trike_vehicle_data *vd = trike_vehicle_data_of(md);
    return vd && trike_model_kind(md) == TRIKE_KIND_QUARTER_CAR ? &vd->qc : NULL;
}
