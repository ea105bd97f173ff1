/* The transfer-function writer (trike/io.h): poles, zeros, gain and coefficients of one
 * channel. Tables for people print 6 significant digits, CSV and JSON the shortest text that
 * reads back exactly. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/format.h"
#include "io/json.h"
#include "io/table.h"
#include "trike/io.h"
#include "linalg/consts.h"

static void root_text(char *buf, size_t size, double complex r)
{
    double re = creal(r), im = cimag(r), mag = cabs(r);
    if (im == 0.0)
        snprintf(buf, size, "%.6g", re == 0.0 ? 0.0 : re);
    else
        snprintf(buf, size, "%.6g %c %.6gi  (wn %.6g Hz, zeta %.4g)", re == 0.0 ? 0.0 : re,
                 im < 0 ? '-' : '+', fabs(im), mag / TRIKE_TWO_PI, mag > 0 ? -re / mag : 0.0);
}

/* one row per root: "pole 1", ... */
static int root_rows(trike_table *t, const char *what, const double complex *z, int n)
{
    char val[256], key[64];
    const char *row[2] = {key, val};
    int rc = TRIKE_OK;
    for (int i = 0; i < n && rc == TRIKE_OK; i++) {
        snprintf(key, sizeof key, "%s %d", what, i + 1);
        root_text(val, sizeof val, z[i]);
        rc = trike_table_add_row(t, row);
    }
    return rc;
}

static struct fy_node *complex_list(trike_json *j, const double complex *z, int n)
{
    struct fy_node *s = trike_json_seq(j);
    for (int i = 0; i < n; i++)
        trike_json_push(j, s, trike_json_complex(j, z[i]));
    return s;
}

static struct fy_node *real_list(trike_json *j, const double *x, int n)
{
    struct fy_node *s = trike_json_seq(j);
    for (int i = 0; i < n; i++)
        trike_json_push(j, s, trike_json_num(j, x[i]));
    return s;
}

int trike_io_write_tf(const trike_tf *tf, const trike_channel_info *ch, trike_format fmt, FILE *fp)
{
    if (fmt == TRIKE_FORMAT_JSON) {
        trike_json j;
        if (trike_json_begin(&j) != TRIKE_OK)
            return TRIKE_ENOMEM;
        struct fy_node *o = trike_json_map(&j);
        trike_json_channel(&j, o, ch);
        trike_json_put(&j, o, "poles", complex_list(&j, tf->poles, tf->npoles));
        trike_json_put(&j, o, "zeros", complex_list(&j, tf->zeros, tf->nzeros));
        trike_json_put(&j, o, "gain", trike_json_num(&j, tf->gain));
        trike_json_put(&j, o, "num", real_list(&j, tf->num, tf->nzeros + 1));
        trike_json_put(&j, o, "den", real_list(&j, tf->den, tf->npoles + 1));
        trike_json_put(&j, o, "dcgain", trike_json_num_or_inf(&j, tf->dcgain));
        trike_json_put(&j, o, "relative_degree", trike_json_int(&j, tf->reldeg));
        trike_json_put(&j, o, "minimum_phase", trike_json_bool(&j, tf->minimum_phase));
        trike_json_put(&j, o, "zeros_at_origin", trike_json_int(&j, tf->zeros_at_origin));
        trike_json_put(&j, o, "zeros_on_imaginary_axis", trike_json_int(&j, tf->zeros_on_axis));
        trike_json_put(&j, o, "zeros_right_half_plane", trike_json_int(&j, tf->zeros_rhp));
        trike_json_put(&j, o, "integrators", trike_json_int(&j, tf->integrators));
        trike_json_put(&j, o, "identically_zero", trike_json_bool(&j, tf->identically_zero));
        trike_json_put(&j, o, "coefficients_reliable", trike_json_bool(&j, !tf->coeff_warning));
        trike_json_put(&j, o, "minimal", trike_json_bool(&j, tf->minimal));
        trike_json_put(&j, o, "fit", trike_json_num(&j, tf->fit));
        trike_json_put(&j, o, "removed_modes", complex_list(&j, tf->removed, tf->nremoved));
        return trike_json_finish(&j, o, fp);
    }
    const int dg = fmt == TRIKE_FORMAT_CSV ? TRIKE_FMT_EXACT : 6;
    static const char *const hdr[] = {"quantity", "value"};
    trike_table *t;
    int rc = trike_table_alloc(&t, 2, hdr);
    if (rc != TRIKE_OK)
        return rc;
    char val[8192], key[64];
    const char *row[2] = {key, val};
#define ROW(k, ...)                                              \
    do {                                                         \
        snprintf(key, sizeof key, "%s", k);                      \
        snprintf(val, sizeof val, __VA_ARGS__);                  \
        if (rc == TRIKE_OK) rc = trike_table_add_row(t, row);    \
    } while (0)
    ROW("channel", "%s -> %s", ch->input_name, ch->output_name);
    ROW("speed", "%g m/s", ch->speed);
    if (tf->identically_zero) {
        ROW("H(s)", "identically zero: the output does not depend on this input");
    } else {
        char g[64], dc[64];
        trike_fmt_num(g, sizeof g, tf->gain, dg);
        trike_fmt_num(dc, sizeof dc, tf->dcgain, dg);
        ROW("gain k", "%s  (H = k prod(s - z) / prod(s - p))", g);
        ROW("DC gain", "%s%s", dc,
            tf->integrators > 0 ? "  (integrators in the loop)" : tf->integrators < 0 ? "  (zeros at s = 0)" : "");
        ROW("relative degree", "%d", tf->reldeg);
        ROW("minimum phase", "%s", tf->minimum_phase ? "yes"
                                   : tf->zeros_rhp ? "no (a zero in the right half-plane)"
                                   : tf->zeros_at_origin == tf->zeros_on_axis ? "no (a zero at the origin)"
                                                                              : "no (a zero on the imaginary axis)");
        if (tf->zeros_at_origin)
            ROW("zeros at origin", "%d (within the rounding level of s = 0)", tf->zeros_at_origin);
        if (tf->integrators)
            ROW("integrators", "%d", tf->integrators);
    }
    if (rc == TRIKE_OK) rc = root_rows(t, "pole", tf->poles, tf->npoles);
    if (rc == TRIKE_OK) rc = root_rows(t, "zero", tf->zeros, tf->nzeros);
    /* the modes this channel cannot see, kept apart (--full shows them as poles) */
    for (int i = 0; i < tf->nremoved; i++) {
        snprintf(key, sizeof key, "hidden mode %d", i + 1);
        root_text(val, sizeof val, tf->removed[i]);
        strncat(val, i == 0 ? "  (uncontrollable or unobservable: not a pole of H)" : "", sizeof val - strlen(val) - 1);
        if (rc == TRIKE_OK) rc = trike_table_add_row(t, row);
    }
    if (!tf->identically_zero) {
        const char *names[2] = {"num", "den"};
        const double *c[2] = {tf->num, tf->den};
        int nc[2] = {tf->nzeros + 1, tf->npoles + 1};
        for (int q = 0; q < 2; q++) {
            val[0] = '\0';
            for (int i = 0; i < nc[q]; i++) {
                char part[40];
                trike_fmt_num(part, sizeof part, c[q][i], dg);
                strncat(val, i ? " " : "", sizeof val - strlen(val) - 1);
                strncat(val, part, sizeof val - strlen(val) - 1);
            }
            snprintf(key, sizeof key, "%s (s^%d ... s^0)", names[q], nc[q] - 1);
            if (rc == TRIKE_OK) rc = trike_table_add_row(t, row);
        }
        if (tf->coeff_warning)
            ROW("warning", "order %d > %d: the coefficients cannot reproduce H accurately; use "
                "poles, zeros and gain", tf->npoles, TRIKE_TF_COEFF_MAX_ORDER);
    }
    if (fmt != TRIKE_FORMAT_CSV && tf->fit > 1e-6)
        ROW("warning", "the poles, zeros and gain reproduce H only to %.2g of its size (ill-conditioned "
            "zeros); trike bode evaluates H itself", tf->fit);
#undef ROW
    if (rc == TRIKE_OK)
        rc = trike_table_write(t, fmt, fp);
    trike_table_free(t);
    return rc;
}
