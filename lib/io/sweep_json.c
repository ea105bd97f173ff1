/* Reading a sweep back from the JSON that trike_sweep_write emits (shards for trike merge). */
#include <stdlib.h>
#include <string.h>
#include "io/yaml.h"
#include "trike/sweep.h"

static int cplx(trike_yaml *y, struct fy_node *n, const char *what, double complex *z)
{
    if (!n || fy_node_get_type(n) != FYNT_SEQUENCE || fy_node_sequence_item_count(n) != 2)
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "%s must be [re, im]", what);
    double re, im;
    int rc = trike_yaml_number(y, fy_node_sequence_get_by_index(n, 0), what, &re);
    if (rc == TRIKE_OK) rc = trike_yaml_number(y, fy_node_sequence_get_by_index(n, 1), what, &im);
    *z = re + I * im;
    return rc;
}

int trike_sweep_read_json(const char *path, trike_sweep *out, trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    trike_yaml y;
    int rc = trike_yaml_open(&y, path, NULL, 0, diag);
    if (rc != TRIKE_OK)
        return rc;
    struct fy_node *sp = trike_yaml_get(y.root, "speeds", NULL), *br = trike_yaml_get(y.root, "branches", NULL),
                   *cr = trike_yaml_get(y.root, "critical_speeds", NULL);
    if (!sp || !br || !cr || fy_node_get_type(sp) != FYNT_SEQUENCE || fy_node_get_type(br) != FYNT_SEQUENCE ||
        fy_node_get_type(cr) != FYNT_SEQUENCE) {
        rc = trike_yaml_fail(&y, y.root, TRIKE_EMODEL, "not a trike sweep (JSON with speeds, branches, critical_speeds)");
        goto done;
    }
    out->npts = fy_node_sequence_item_count(sp);
    out->n = fy_node_sequence_item_count(br);
    int nc = fy_node_sequence_item_count(cr);
    out->speeds = malloc((size_t)(out->npts > 0 ? out->npts : 1) * sizeof *out->speeds);
    out->eig = malloc((size_t)(out->npts * out->n > 0 ? out->npts * out->n : 1) * sizeof *out->eig);
    out->label = calloc((size_t)(out->n > 0 ? out->n : 1), sizeof *out->label);
    out->crit = calloc((size_t)nc + 1, sizeof *out->crit);
    if (!out->speeds || !out->eig || !out->label || !out->crit) {
        rc = trike_yaml_fail(&y, NULL, TRIKE_ENOMEM, "out of memory");
        goto done;
    }
    /* sequences are walked with their iterator: fy_node_sequence_get_by_index walks the list
     * from its head, which made reading a 10^5-speed shard quadratic */
    void *it = NULL;
    for (int k = 0; rc == TRIKE_OK && k < out->npts; k++)
        rc = trike_yaml_number(&y, fy_node_sequence_iterate(sp, &it), "speeds[]", &out->speeds[k]);
    void *bit = NULL;
    for (int b = 0; rc == TRIKE_OK && b < out->n; b++) {
        struct fy_node *bn = fy_node_sequence_iterate(br, &bit), *ev = trike_yaml_get(bn, "eigenvalues", NULL);
        struct fy_node *lb = trike_yaml_get(bn, "label", NULL);
        if (lb) rc = trike_yaml_string(&y, lb, "label", out->label[b], sizeof out->label[b]);
        if (rc == TRIKE_OK && (!ev || fy_node_get_type(ev) != FYNT_SEQUENCE || fy_node_sequence_item_count(ev) != out->npts))
            rc = trike_yaml_fail(&y, bn, TRIKE_EMODEL, "branch %d: eigenvalues must list one [re, im] per speed", b);
        void *eit = NULL;
        for (int k = 0; rc == TRIKE_OK && k < out->npts; k++)
            rc = cplx(&y, fy_node_sequence_iterate(ev, &eit), "eigenvalue", &out->eig[(size_t)k * out->n + b]);
    }
    void *cit = NULL;
    for (int i = 0; rc == TRIKE_OK && i < nc; i++) {
        struct fy_node *c = fy_node_sequence_iterate(cr, &cit);
        trike_critical *t = &out->crit[i];
        double bb;
        char kind[32] = "";
        rc = trike_yaml_number(&y, trike_yaml_get(c, "branch", NULL), "branch", &bb);
        if (rc == TRIKE_OK) rc = trike_yaml_number(&y, trike_yaml_get(c, "speed", NULL), "speed", &t->speed);
        if (rc == TRIKE_OK) rc = cplx(&y, trike_yaml_get(c, "eigenvalue", NULL), "eigenvalue", &t->eigenvalue);
        if (rc == TRIKE_OK) rc = trike_yaml_string(&y, trike_yaml_get(c, "kind", NULL), "kind", kind, sizeof kind);
        if (rc == TRIKE_OK && !(bb >= 0 && bb < out->n))
            rc = trike_yaml_fail(&y, c, TRIKE_EMODEL, "branch index %g out of range", bb);
        t->branch = (int)bb;
        int kk = -1;
        for (int q = 0; q < 4; q++)
            if (!strcmp(kind, trike_critical_kind_name((trike_critical_kind)q)))
                kk = q;
        if (rc == TRIKE_OK && kk < 0)
            rc = trike_yaml_fail(&y, c, TRIKE_EMODEL, "unknown kind '%s'", kind);
        t->kind = (trike_critical_kind)kk;
        out->ncrit++;
    }
done:
    trike_yaml_close(&y);
    if (rc != TRIKE_OK)
        trike_sweep_free(out);
    return rc;
}
