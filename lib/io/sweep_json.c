/* The sweep's JSON: written by trike_io_write_sweep (with its tables and CSV, at the end of
 * this file) and read back by trike_io_read_sweep (shards for trike merge), so that the
 * layout written and the layout read are in one place.
 *
 * A shard of 10^5 speeds is 135 MB of JSON. The general reader (libfyaml's document, then
 * the checks below) takes about 20 s for that, so the exact layout trike_io_write_sweep emits is
 * first read by a one-pass parser of just that structure (a few s, mostly strtod), through a
 * 1 MB buffer into a store on disk (model/sweep_store.h), column by column. Anything
 * else (keys in another order, an escape in a label, a null, a syntax error, a short list)
 * makes the fast path give up, and the general reader takes over with its file:line:column
 * messages: the fast path never reports an error itself. */
#include <math.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>
#include "io/format.h"
#include "io/json.h"
#include "io/table.h"
#include "trike/dtoa.h"
#include "trike/io.h"
#include "model/sweep_store.h"
#include "io/yaml.h"
#include "trike/sweep.h"

/* The text, whole in memory (fp == NULL) or read through a 1 MB buffer with at least LOOK
   bytes ahead of p (or the end of the file): every token of trike's layout is shorter. Fuzz
   builds use 512 bytes, so that inputs of a few KB cross refills. */
#ifdef TRIKE_FUZZ_BUILD
enum { LOOK = 128, BUFSZ = 512 };
#else
enum { LOOK = 128, BUFSZ = 1 << 20 };
#endif

typedef struct cursor {
    const char *p, *end;
    FILE *fp;
    char *buf;
    int eof;
} cursor;

/* reads more of the file behind the unread text, whatever is left of the buffer; 0 at the end
   or when the buffer is full */
static int refill(cursor *c)
{
    const size_t rest = (size_t)(c->end - c->p);
    if (!c->fp || c->eof || rest >= BUFSZ - 1)
        return 0;
    memmove(c->buf, c->p, rest);
    const size_t r = fread(c->buf + rest, 1, BUFSZ - 1 - rest, c->fp);
    if (r == 0)
        c->eof = 1;
    c->p = c->buf;
    c->end = c->buf + rest + r;
    c->buf[rest + r] = '\0';
    return r > 0;
}

/* at least LOOK bytes ahead of p, or the end of the file */
static void fill(cursor *c)
{
    if (c->end - c->p < LOOK)
        refill(c);
}

static void skip_ws(cursor *c)
{
    for (;;) {
        fill(c);
        while (c->p < c->end && (*c->p == ' ' || *c->p == '\n' || *c->p == '\r' || *c->p == '\t'))
            c->p++;
        if (c->p < c->end || !c->fp || c->eof)
            break;
    }
    fill(c);
}

static int lit(cursor *c, const char *s)
{
    skip_ws(c);
    size_t n = strlen(s);
    if ((size_t)(c->end - c->p) < n || memcmp(c->p, s, n) != 0)
        return 0;
    c->p += n;
    return 1;
}

/* a JSON number (the text is NUL-terminated, so strtod cannot run past it); one longer than
   the lookahead (zeros written out) is read whole first */
static int number(cursor *c, double *v)
{
    skip_ws(c);
    if (c->p >= c->end || !(*c->p == '-' || (*c->p >= '0' && *c->p <= '9')))
        return 0;
    for (;;) {
        const char *q = c->p;
        while (q < c->end && (*q == '-' || *q == '+' || *q == '.' || *q == 'e' || *q == 'E' || (*q >= '0' && *q <= '9')))
            q++;
        if (q < c->end || !refill(c))
            break;
    }
    char *e;
    *v = strtod(c->p, &e);
    if (e == c->p || e > c->end || (e == c->end && c->fp && !c->eof) || !isfinite(*v))
        return 0;
    c->p = e;
    return 1;
}

/* a string without escapes that fits buf */
static int string(cursor *c, char *buf, size_t cap)
{
    if (!lit(c, "\""))
        return 0;
    size_t k = 0;
    while (c->p < c->end && *c->p != '"') {
        if (*c->p == '\\' || (unsigned char)*c->p < 0x20 || k + 1 >= cap)
            return 0;
        buf[k++] = *c->p++;
    }
    if (c->p >= c->end)
        return 0;
    c->p++;
    buf[k] = '\0';
    return 1;
}

/* [re, im] */
static int pair(cursor *c, double complex *z)
{
    double re, im;
    if (!lit(c, "[") || !number(c, &re) || !lit(c, ",") || !number(c, &im) || !lit(c, "]"))
        return 0;
    *z = re + I * im;
    return 1;
}

static int grow(void **p, size_t *cap, size_t need, size_t size)
{
    if (need <= *cap)
        return 1;
    size_t c = *cap ? *cap : 64;
    while (c < need)
        c *= 2;
    void *q = realloc(*p, c * size);
    if (!q)
        return 0;
    *p = q;
    *cap = c;
    return 1;
}

/* a "0123456789abcdef" hash */
static int hex_hash(const char *s, unsigned long long *h)
{
    char *end;
    if (strlen(s) != 16)
        return 0;
    *h = strtoull(s, &end, 16);
    return *end == '\0';
}

/* "provenance": {...} in trike_io_write_sweep's layout (the "shard" pair only for shards) */
static int read_provenance_fast(cursor *c, trike_sweep_provenance *pv)
{
    char mh[32], gh[32];
    double count, k = 0, n = 0;
    int ok = lit(c, "\"provenance\"") && lit(c, ":") && lit(c, "{") && lit(c, "\"trike\"") && lit(c, ":") &&
             string(c, pv->version, sizeof pv->version) && lit(c, ",") && lit(c, "\"model\"") && lit(c, ":") &&
             string(c, pv->model, sizeof pv->model) && lit(c, ",") && lit(c, "\"model_hash\"") && lit(c, ":") &&
             string(c, mh, sizeof mh) && hex_hash(mh, &pv->model_hash) && lit(c, ",") && lit(c, "\"set\"") &&
             lit(c, ":") && string(c, pv->set, sizeof pv->set) && lit(c, ",") && lit(c, "\"grid\"") && lit(c, ":") &&
             lit(c, "{") && lit(c, "\"count\"") && lit(c, ":") && number(c, &count) && lit(c, ",") &&
             lit(c, "\"first\"") && lit(c, ":") && number(c, &pv->grid_first) && lit(c, ",") && lit(c, "\"last\"") &&
             lit(c, ":") && number(c, &pv->grid_last) && lit(c, ",") && lit(c, "\"hash\"") && lit(c, ":") &&
             string(c, gh, sizeof gh) && hex_hash(gh, &pv->grid_hash) && lit(c, "}");
    int comma = ok && lit(c, ",");
    if (comma && lit(c, "\"shard\"")) {
        ok = lit(c, ":") && lit(c, "[") && number(c, &k) && lit(c, ",") && number(c, &n) && lit(c, "]") && k >= 1 &&
             k <= n && n <= 1e6 && k == floor(k) && n == floor(n);
        comma = ok && lit(c, ",");
    }
    if (comma) {
        char dg[32];
        ok = lit(c, "\"digest\"") && lit(c, ":") && string(c, dg, sizeof dg) && hex_hash(dg, &pv->digest);
        pv->has_digest = ok;
    }
    ok = ok && lit(c, "}") && count >= 1 && count <= INT32_MAX && count == floor(count);
    if (ok) {
        pv->present = 1;
        pv->grid_count = (int)count;
        pv->shard = (int)k;
        pv->nshard = (int)n;
    }
    return ok;
}

/* 1 with out filled (spooled: its points in a store, column by column), or 0 (out empty) when
   the text is not exactly trike_io_write_sweep's layout */
static int read_fast(cursor *c, trike_sweep *out)
{
    trike_sweep_store *st = NULL;
    char(*label)[48] = NULL;
    trike_critical *crit = NULL;
    size_t cl = 0, cc = 0;
    long npts = 0;
    int n = 0, ncrit = 0, ok = trike_sweep_store_open(&st, 1) == TRIKE_OK;
    ok = ok && lit(c, "{") && lit(c, "\"speeds\"") && lit(c, ":") && lit(c, "[") &&
         trike_sweep_store_column_begin(st, 0) == TRIKE_OK;
    if (ok && !lit(c, "]")) {
        do {
            double u;
            ok = number(c, &u) && trike_sweep_store_column_add_real(st, &u, 1) == TRIKE_OK;
            npts += ok;
        } while (ok && lit(c, ","));
        ok = ok && lit(c, "]");
    }
    ok = ok && trike_sweep_store_column_end(st) == TRIKE_OK;
    ok = ok && npts > 0 && npts <= INT32_MAX && lit(c, ",") && lit(c, "\"branches\"") && lit(c, ":") && lit(c, "[");
    if (ok && !lit(c, "]")) {
        do {
            ok = grow((void **)&label, &cl, (size_t)n + 1, sizeof *label) && lit(c, "{") &&
                 lit(c, "\"label\"") && lit(c, ":") && string(c, label[n], sizeof label[n]) &&
                 lit(c, ",") && lit(c, "\"eigenvalues\"") && lit(c, ":") && lit(c, "[") &&
                 trike_sweep_store_column_begin(st, n + 1) == TRIKE_OK;
            for (long k = 0; ok && k < npts; k++) {
                double complex z;
                ok = (k == 0 || lit(c, ",")) && pair(c, &z) && trike_sweep_store_column_add(st, &z, 1) == TRIKE_OK;
            }
            ok = ok && lit(c, "]") && lit(c, "}") && trike_sweep_store_column_end(st) == TRIKE_OK;
            n += ok;
        } while (ok && lit(c, ","));
        ok = ok && lit(c, "]");
    }
    ok = ok && n > 0 && lit(c, ",") && lit(c, "\"critical_speeds\"") && lit(c, ":") && lit(c, "[");
    if (ok && !lit(c, "]")) {
        do {
            ok = grow((void **)&crit, &cc, (size_t)ncrit + 1, sizeof *crit);
            trike_critical *t = ok ? &crit[ncrit] : NULL;
            double bb = -1;
            char kind[32];
            ok = ok && lit(c, "{") && lit(c, "\"branch\"") && lit(c, ":") && number(c, &bb) &&
                 lit(c, ",") && lit(c, "\"label\"") && lit(c, ":") && string(c, t->label, sizeof t->label) &&
                 lit(c, ",") && lit(c, "\"kind\"") && lit(c, ":") && string(c, kind, sizeof kind) &&
                 lit(c, ",") && lit(c, "\"speed\"") && lit(c, ":") && number(c, &t->speed) &&
                 lit(c, ",") && lit(c, "\"eigenvalue\"") && lit(c, ":") && pair(c, &t->eigenvalue) &&
                 lit(c, "}") && bb >= 0 && bb < n && bb == (int)bb;
            int kk = -1;
            for (int q = 0; ok && q < 4; q++)
                if (!strcmp(kind, trike_critical_kind_name((trike_critical_kind)q)))
                    kk = q;
            ok = ok && kk >= 0;
            if (ok) {
                t->branch = (int)bb;
                t->kind = (trike_critical_kind)kk;
            }
            ncrit += ok;
        } while (ok && lit(c, ","));
        ok = ok && lit(c, "]");
    }
    trike_sweep_provenance pv;
    memset(&pv, 0, sizeof pv);
    if (ok && lit(c, ","))
        ok = read_provenance_fast(c, &pv);
    ok = ok && lit(c, "}");
    skip_ws(c);
    ok = ok && c->p == c->end && (!c->fp || (c->eof && !ferror(c->fp)));
    if (ok) {
        out->n = n;
        out->npts = (int)npts;
        out->store = st;
        out->label = label;
        out->ncrit = ncrit;
        out->prov = pv;
        out->crit = crit ? crit : calloc(1, sizeof *crit);
        if (!out->crit) {
            trike_sweep_free(out);
            return 0;
        }
        return 1;
    }
    trike_sweep_store_close(st);
    free(label);
    free(crit);
    return 0;
}

/* a spooled sweep into memory (speeds, eig), the store let go */
static int unspool(trike_sweep *sw)
{
    double *u = malloc((size_t)sw->npts * sizeof *u);
    double complex *e = malloc((size_t)sw->npts * (size_t)sw->n * sizeof *e);
    int rc = u && e ? trike_sweep_points(sw, 0, sw->npts, u, e) : TRIKE_ENOMEM;
    if (rc != TRIKE_OK) {
        free(u);
        free(e);
        return rc;
    }
    sw->speeds = u;
    sw->eig = e;
    trike_sweep_store_close(sw->store);
    sw->store = NULL;
    return TRIKE_OK;
}

static int cplx(trike_yaml *y, struct fy_node *n, const char *what, double complex *z)
{
    if (!n || fy_node_get_type(n) != FYNT_SEQUENCE || fy_node_sequence_item_count(n) != 2)
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "%s must be [re, im]", what);
    double re = 0.0, im = 0.0;
    int rc = trike_yaml_number(y, fy_node_sequence_get_by_index(n, 0), what, &re);
    if (rc == TRIKE_OK) rc = trike_yaml_number(y, fy_node_sequence_get_by_index(n, 1), what, &im);
    *z = re + I * im;
    return rc;
}

static int hash_field(trike_yaml *y, struct fy_node *map, const char *key, unsigned long long *h)
{
    char buf[32];
    struct fy_node *n = trike_yaml_get(map, key, NULL);
    int rc = trike_yaml_string(y, n, key, buf, sizeof buf);
    if (rc == TRIKE_OK && !hex_hash(buf, h))
        rc = trike_yaml_fail(y, n, TRIKE_EMODEL, "%s must be 16 hexadecimal digits", key);
    return rc;
}

/* the general reader's "provenance" */
static int read_provenance(trike_yaml *y, struct fy_node *pn, trike_sweep_provenance *pv)
{
    static const char *const keys[] = {"trike", "model", "model_hash", "set", "grid", "shard", "digest", NULL};
    static const char *const gkeys[] = {"count", "first", "last", "hash", NULL};
    struct fy_node *g = trike_yaml_get(pn, "grid", NULL), *sh = trike_yaml_get(pn, "shard", NULL);
    double count = 0, k = 0, n = 0;
    int rc = trike_yaml_check_keys(y, pn, keys, "provenance");
    if (rc == TRIKE_OK) rc = trike_yaml_string(y, trike_yaml_get(pn, "trike", NULL), "trike", pv->version, sizeof pv->version);
    if (rc == TRIKE_OK) rc = trike_yaml_string(y, trike_yaml_get(pn, "model", NULL), "model", pv->model, sizeof pv->model);
    if (rc == TRIKE_OK) rc = hash_field(y, pn, "model_hash", &pv->model_hash);
    if (rc == TRIKE_OK) rc = trike_yaml_string(y, trike_yaml_get(pn, "set", NULL), "set", pv->set, sizeof pv->set);
    if (rc == TRIKE_OK) rc = trike_yaml_check_keys(y, g, gkeys, "provenance grid");
    if (rc == TRIKE_OK) rc = trike_yaml_number(y, trike_yaml_get(g, "count", NULL), "grid count", &count);
    if (rc == TRIKE_OK) rc = trike_yaml_number(y, trike_yaml_get(g, "first", NULL), "grid first", &pv->grid_first);
    if (rc == TRIKE_OK) rc = trike_yaml_number(y, trike_yaml_get(g, "last", NULL), "grid last", &pv->grid_last);
    if (rc == TRIKE_OK) rc = hash_field(y, g, "hash", &pv->grid_hash);
    if (rc == TRIKE_OK && trike_yaml_get(pn, "digest", NULL)) {
        rc = hash_field(y, pn, "digest", &pv->digest);
        pv->has_digest = rc == TRIKE_OK;
    }
    if (rc == TRIKE_OK && !(count >= 1 && count <= INT32_MAX && count == floor(count)))
        rc = trike_yaml_fail(y, g, TRIKE_EMODEL, "the grid's count must be a whole number from 1");
    if (rc == TRIKE_OK && sh) {
        if (fy_node_get_type(sh) != FYNT_SEQUENCE || fy_node_sequence_item_count(sh) != 2)
            rc = trike_yaml_fail(y, sh, TRIKE_EMODEL, "shard must be [K, N]");
        if (rc == TRIKE_OK) rc = trike_yaml_number(y, fy_node_sequence_get_by_index(sh, 0), "shard K", &k);
        if (rc == TRIKE_OK) rc = trike_yaml_number(y, fy_node_sequence_get_by_index(sh, 1), "shard N", &n);
        if (rc == TRIKE_OK && !(k >= 1 && k <= n && n <= 1e6 && k == floor(k) && n == floor(n)))
            rc = trike_yaml_fail(y, sh, TRIKE_EMODEL, "shard must be [K, N] with 1 <= K <= N");
    }
    if (rc == TRIKE_OK) {
        pv->present = 1;
        pv->grid_count = (int)count;
        pv->shard = (int)k;
        pv->nshard = (int)n;
    }
    return rc;
}

static int read_json(const char *path, int spool, trike_sweep *out, trike_diag *diag)
{
    memset(out, 0, sizeof *out);
    size_t len = 0;
    char *text = NULL, msg[300];
    struct stat sb;
    FILE *fp = stat(path, &sb) == 0 && S_ISREG(sb.st_mode) ? fopen(path, "rb") : NULL;
    if (fp) { /* a regular file: read once through a buffer, and again by the general reader */
        cursor c = {NULL, NULL, fp, malloc(BUFSZ), 0};
        int ok = 0;
        if (c.buf) {
            c.p = c.end = c.buf;
            ok = read_fast(&c, out);
        }
        free(c.buf);
        fclose(fp);
        if (ok) {
            const int rc = spool ? TRIKE_OK : unspool(out);
            if (rc != TRIKE_OK)
                trike_sweep_free(out);
            return rc;
        }
    } else {
        if (trike_yaml_read_all(path, &text, &len, msg, sizeof msg) != TRIKE_OK)
            text = NULL; /* the general reader below reads it again and reports */
        cursor c = {text, text + len, NULL, NULL, 1};
        if (text && memchr(text, '\0', len) == NULL && read_fast(&c, out)) {
            free(text);
            const int rc = spool ? TRIKE_OK : unspool(out);
            if (rc != TRIKE_OK)
                trike_sweep_free(out);
            return rc;
        }
    }
    /* the general reader, on the same bytes (the fast one takes only trike's own layout) */
    trike_yaml y;
    int rc = trike_yaml_open(&y, path, text, text ? len : 0, diag);
    if (rc != TRIKE_OK) {
        free(text);
        return rc;
    }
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
    /* sizes in size_t, refused before allocating when the product would overflow (65536
       speeds times 65537 branches overflowed an int and wrote past a 1 MB block) */
    const size_t np = out->npts > 0 ? (size_t)out->npts : 1, nb = out->n > 0 ? (size_t)out->n : 1;
    /* each of the npts x n eigenvalues takes at least 5 bytes ([0,0]) of the text */
    if (np > SIZE_MAX / sizeof *out->eig / nb || np * nb > y.len / 5 + 1) {
        rc = trike_yaml_fail(&y, br, TRIKE_EMODEL,
                             "%d speeds x %d branches cannot be listed in %zu bytes: each branch must list one "
                             "[re, im] per speed", out->npts, out->n, y.len);
        goto done;
    }
    out->speeds = malloc(np * sizeof *out->speeds);
    out->eig = malloc(np * nb * sizeof *out->eig);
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
        struct fy_node *cl = trike_yaml_get(c, "label", NULL); /* the branch's label, as the fast path reads it */
        if (rc == TRIKE_OK && cl) rc = trike_yaml_string(&y, cl, "label", t->label, sizeof t->label);
        if (rc == TRIKE_OK && !(bb >= 0 && bb < out->n && bb == floor(bb)))
            rc = trike_yaml_fail(&y, c, TRIKE_EMODEL, "branch index %g is not one of the %d branches", bb, out->n);
        t->branch = rc == TRIKE_OK ? (int)bb : 0; /* converted only when in range (UBSan, fuzz_shard) */
        int kk = -1;
        for (int q = 0; q < 4; q++)
            if (!strcmp(kind, trike_critical_kind_name((trike_critical_kind)q)))
                kk = q;
        if (rc == TRIKE_OK && kk < 0)
            rc = trike_yaml_fail(&y, c, TRIKE_EMODEL, "unknown kind '%s'", kind);
        t->kind = (trike_critical_kind)kk;
        out->ncrit++;
    }
    struct fy_node *pn = trike_yaml_get(y.root, "provenance", NULL);
    if (rc == TRIKE_OK && pn)
        rc = read_provenance(&y, pn, &out->prov);
done:
    trike_yaml_close(&y);
    free(text);
    if (rc != TRIKE_OK)
        trike_sweep_free(out);
    return rc;
}

/* a file that records its digest holds what was written: checked */
static int check_digest(const char *path, trike_sweep *out, int rc, trike_diag *diag)
{
    if (rc != TRIKE_OK || !out->prov.has_digest)
        return rc;
    unsigned long long h = 0;
    rc = trike_sweep_digest(out, &h);
    if (rc == TRIKE_OK && h != out->prov.digest) {
        if (diag) {
            memset(diag, 0, sizeof *diag);
            snprintf(diag->file, sizeof diag->file, "%s", path);
            snprintf(diag->message, sizeof diag->message,
                     "the sweep's content does not match the digest it records (%016llx, the content's %016llx): "
                     "the file was edited or cut after trike wrote it",
                     out->prov.digest, h);
        }
        rc = TRIKE_EMODEL;
    }
    if (rc != TRIKE_OK)
        trike_sweep_free(out);
    return rc;
}

int trike_io_read_sweep(const char *path, trike_sweep *out, trike_diag *diag)
{
    return check_digest(path, out, read_json(path, 0, out, diag), diag);
}

int trike_io_read_sweep_spooled(const char *path, trike_sweep *out, trike_diag *diag)
{
    return check_digest(path, out, read_json(path, 1, out, diag), diag);
}

/* ---- writing ------------------------------------------------------------------------------ */

/* The sweep's JSON is written as it goes, in the layout libfyaml's emitter gives the other
 * writers (two-space indent, one value per line): a 10^5-speed sweep has 3.4 million numbers,
 * and building them into a document first took 24 s where this takes a few. */
static const char spaces[] = "                                "; /* 16 levels */

static void json_indent(FILE *fp, int level)
{
    fwrite(spaces, 1, (size_t)(2 * level), fp);
}

/* "<indent>v,\n" at buf; returns its length */
static size_t num_line(char *buf, int level, double v, int last)
{
    memcpy(buf, spaces, (size_t)(2 * level));
    size_t k = (size_t)(2 * level);
    k += trike_json_format_num(v, buf + k);
    if (!last)
        buf[k++] = ',';
    buf[k++] = '\n';
    return k;
}

static void json_num_line(FILE *fp, int level, double v, int last)
{
    char buf[128];
    fwrite(buf, 1, num_line(buf, level, v, last), fp);
}

/* [re, im] on four lines at buf; returns the length (at most 4 * level + 2 * 40 + 12) */
static size_t complex_lines(char *buf, int level, double complex z, int last)
{
    size_t k = (size_t)(2 * level);
    memcpy(buf, spaces, k);
    buf[k++] = '[';
    buf[k++] = '\n';
    k += num_line(buf + k, level + 1, creal(z), 0);
    k += num_line(buf + k, level + 1, cimag(z), 1);
    memcpy(buf + k, spaces, (size_t)(2 * level));
    k += (size_t)(2 * level);
    buf[k++] = ']';
    if (!last)
        buf[k++] = ',';
    buf[k++] = '\n';
    return k;
}

static void json_str_field(FILE *fp, int level, const char *key, const char *val)
{
    char buf[6 * sizeof(((trike_sweep_provenance *)0)->model) + 64]; /* labels, kinds, the model's name */
    trike_json_quote(val, buf, sizeof buf);
    json_indent(fp, level);
    fprintf(fp, "\"%s\": %s,\n", key, buf);
}

/* a spooled sweep is read a block at a time */
enum { SWEEP_BLOCK = 4096, POINT_TEXT = 256 };

/* A block of a branch's eigenvalues as JSON lines. Formatting is most of the JSON's cost
   beyond the sweep, and the machine's other cores are idle by then: two blocks are formatted
   at once (one by a helper thread) while a third thread writes the two before them; the bytes
   are written in order, the same for any number of cores. */
typedef struct eig_text {
    const double complex *z;
    int m, last; /* values; whether the block ends the branch */
    char *text;
    size_t len;
    FILE *fp;
} eig_text;

static void *format_eigs(void *arg)
{
    eig_text *t = arg;
    t->len = 0;
    for (int k = 0; k < t->m; k++)
        t->len += complex_lines(t->text + t->len, 4, t->z[k], t->last && k + 1 == t->m);
    return NULL;
}

static void *write_eigs(void *arg)
{
    eig_text *t = arg;
    fwrite(t[0].text, 1, t[0].len, t[0].fp);
    fwrite(t[1].text, 1, t[1].len, t[1].fp);
    return NULL;
}

/* branch b's "eigenvalues" lines; eb: 4 x SWEEP_BLOCK values, text: 4 x SWEEP_BLOCK x
   POINT_TEXT bytes (two pairs of blocks: one being formatted, one being written) */
static int branch_lines(const trike_sweep *sw, int b, double complex *eb, char *text, int threads, FILE *fp)
{
    int rc = TRIKE_OK, writing = 0, par = 0;
    eig_text t[2][2];
    pthread_t wr;
    for (int k0 = 0; rc == TRIKE_OK && k0 < sw->npts; k0 += 2 * SWEEP_BLOCK, par ^= 1) {
        eig_text *p = t[par];
        for (int h = 0; h < 2; h++) {
            const size_t slot = (size_t)(2 * par + h);
            const int a = k0 + h * SWEEP_BLOCK, m = a >= sw->npts ? 0 : sw->npts - a < SWEEP_BLOCK ? sw->npts - a : SWEEP_BLOCK;
            p[h] = (eig_text){eb + slot * SWEEP_BLOCK, m, a + m == sw->npts, text + slot * SWEEP_BLOCK * POINT_TEXT, 0, fp};
            if (m > 0 && rc == TRIKE_OK)
                rc = trike_sweep_branch(sw, b, a, m, eb + slot * SWEEP_BLOCK);
        }
        if (rc != TRIKE_OK)
            break;
        pthread_t th;
        const int two = threads > 1 && p[1].m > 0 && pthread_create(&th, NULL, format_eigs, &p[1]) == 0;
        format_eigs(&p[0]);
        if (two)
            pthread_join(th, NULL);
        else
            format_eigs(&p[1]);
        if (writing)
            pthread_join(wr, NULL);
        writing = threads > 1 && pthread_create(&wr, NULL, write_eigs, p) == 0;
        if (!writing)
            write_eigs(p);
    }
    if (writing)
        pthread_join(wr, NULL);
    return rc;
}

static int sweep_json(const trike_sweep *sw, int nk, const char *const *keys, const double *dudp, FILE *fp)
{
    const int n = sw->n;
    double *ub = malloc(SWEEP_BLOCK * sizeof *ub);
    double complex *eb = malloc(4 * SWEEP_BLOCK * sizeof *eb);
    char *text = malloc((size_t)4 * SWEEP_BLOCK * POINT_TEXT);
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    int rc = ub && eb && text ? TRIKE_OK : TRIKE_ENOMEM;
    fputs("{\n  \"speeds\": [", fp);
    fputs(sw->npts ? "\n" : "]", fp);
    for (int k0 = 0; rc == TRIKE_OK && k0 < sw->npts; k0 += SWEEP_BLOCK) {
        const int m = sw->npts - k0 < SWEEP_BLOCK ? sw->npts - k0 : SWEEP_BLOCK;
        rc = trike_sweep_points(sw, k0, m, ub, NULL);
        for (int k = 0; rc == TRIKE_OK && k < m; k++)
            json_num_line(fp, 2, ub[k], k0 + k + 1 == sw->npts);
    }
    if (sw->npts)
        fputs("  ]", fp);
    fputs(",\n  \"branches\": [", fp);
    fputs(n ? "\n" : "]", fp);
    for (int b = 0; rc == TRIKE_OK && b < n; b++) {
        fputs("    {\n", fp);
        json_str_field(fp, 3, "label", sw->label[b]);
        fputs("      \"eigenvalues\": [", fp);
        fputs(sw->npts ? "\n" : "]", fp);
        rc = branch_lines(sw, b, eb, text, cores > 1 ? 2 : 1, fp);
        fputs(sw->npts ? "      ]\n" : "\n", fp);
        fputs(b + 1 < n ? "    },\n" : "    }\n", fp);
    }
    free(ub);
    free(eb);
    free(text);
    if (rc != TRIKE_OK)
        return rc;
    if (n)
        fputs("  ]", fp);
    fputs(",\n  \"critical_speeds\": [", fp);
    fputs(sw->ncrit ? "\n" : "]", fp);
    for (int i = 0; i < sw->ncrit; i++) {
        const trike_critical *c = &sw->crit[i];
        fputs("    {\n", fp);
        fprintf(fp, "      \"branch\": %d,\n", c->branch);
        json_str_field(fp, 3, "label", c->label);
        json_str_field(fp, 3, "kind", trike_critical_kind_name(c->kind));
        char buf[40];
        trike_json_format_num(c->speed, buf);
        fprintf(fp, "      \"speed\": %s,\n      \"eigenvalue\": [\n", buf);
        json_num_line(fp, 4, creal(c->eigenvalue), 0);
        json_num_line(fp, 4, cimag(c->eigenvalue), 1);
        fputs(nk ? "      ],\n      \"sensitivity\": {\n" : "      ]\n", fp);
        for (int q = 0; q < nk; q++) {
            const double v = dudp[(size_t)i * nk + q];
            trike_json_format_num(v, buf);
            char key[6 * 96 + 8];
            trike_json_quote(keys[q], key, sizeof key);
            json_indent(fp, 4);
            fprintf(fp, "%s: %s%s\n", key, buf, q + 1 < nk ? "," : ""); /* null if not finite */
        }
        if (nk)
            fputs("      }\n", fp);
        fputs(i + 1 < sw->ncrit ? "    },\n" : "    }\n", fp);
    }
    if (sw->ncrit)
        fputs("  ]", fp);
    if (sw->prov.present) { /* where the sweep came from (trike merge checks it) */
        const trike_sweep_provenance *p = &sw->prov;
        char buf[40];
        fputs(",\n  \"provenance\": {\n", fp);
        json_str_field(fp, 2, "trike", p->version);
        json_str_field(fp, 2, "model", p->model);
        fprintf(fp, "    \"model_hash\": \"%016llx\",\n", p->model_hash);
        char set[6 * sizeof p->set + 8];
        trike_json_quote(p->set, set, sizeof set);
        fprintf(fp, "    \"set\": %s,\n    \"grid\": {\n      \"count\": %d,\n", set, p->grid_count);
        trike_json_format_num(p->grid_first, buf);
        fprintf(fp, "      \"first\": %s,\n", buf);
        trike_json_format_num(p->grid_last, buf);
        fprintf(fp, "      \"last\": %s,\n      \"hash\": \"%016llx\"\n    }", buf, p->grid_hash);
        if (p->nshard > 0)
            fprintf(fp, ",\n    \"shard\": [\n      %d,\n      %d\n    ]", p->shard, p->nshard);
        unsigned long long dg = 0; /* what this file holds, for the readers to check */
        if (trike_sweep_digest(sw, &dg) != TRIKE_OK)
            return TRIKE_EIO;
        fprintf(fp, ",\n    \"digest\": \"%016llx\"", dg);
        fputs("\n  }", fp);
    }
    fputs("\n}\n", fp);
    return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
}

int trike_io_write_sweep(const trike_sweep *sw, trike_format fmt, FILE *fp)
{
    return trike_io_write_sweep_sens(sw, 0, NULL, NULL, fmt, fp);
}

int trike_io_write_sweep_sens(const trike_sweep *sw, int nk, const char *const *keys, const double *dudp,
                              trike_format fmt, FILE *fp)
{
    const int n = sw->n;
    if (nk < 0 || nk > TRIKE_MODES_MAX_SENS || (nk && fmt == TRIKE_FORMAT_CSV))
        return TRIKE_EINVAL;
    if (fmt == TRIKE_FORMAT_JSON)
        return sweep_json(sw, nk, keys, dudp, fp);
    trike_table *t;
    int rc;
    if (fmt == TRIKE_FORMAT_CSV) { /* a row at a time (a table of strings took 380 MB for 10^5 speeds) */
        static const char *const hdr[] = {"speed_m_s", "branch", "label", "re", "im"};
        static const int none[5];
        trike_table_write_row(fp, fmt, 5, hdr, none, none, 1);
        double *ub = malloc(SWEEP_BLOCK * sizeof *ub);
        double complex *eb = malloc((size_t)SWEEP_BLOCK * (size_t)(n > 0 ? n : 1) * sizeof *eb);
        rc = ub && eb ? TRIKE_OK : TRIKE_ENOMEM;
        for (int k0 = 0; rc == TRIKE_OK && k0 < sw->npts; k0 += SWEEP_BLOCK) {
            const int m = sw->npts - k0 < SWEEP_BLOCK ? sw->npts - k0 : SWEEP_BLOCK;
            rc = trike_sweep_points(sw, k0, m, ub, eb);
            for (int k = 0; rc == TRIKE_OK && k < m; k++)
                for (int b = 0; b < n; b++) {
                    char c[5][64];
                    const char *cells[5] = {c[0], c[1], sw->label[b], c[3], c[4]};
                    trike_fmt_exact(c[0], ub[k]);
                    snprintf(c[1], sizeof c[1], "%d", b);
                    trike_fmt_exact(c[3], creal(eb[(size_t)k * n + b]));
                    trike_fmt_exact(c[4], cimag(eb[(size_t)k * n + b]));
                    trike_table_write_row(fp, fmt, 5, cells, none, none, 0);
                }
        }
        free(ub);
        free(eb);
        if (rc != TRIKE_OK)
            return rc;
        return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
    } else {
        const char *hdr[5 + TRIKE_MODES_MAX_SENS] = {"critical speed [m/s]", "[km/h]", "mode", "what happens",
                                                     "eigenvalue there [1/s]"};
        char sh[TRIKE_MODES_MAX_SENS][96];
        for (int q = 0; q < nk; q++) {
            snprintf(sh[q], sizeof sh[q], "d(speed)/d(%s)", keys[q]);
            hdr[5 + q] = sh[q];
        }
        rc = trike_table_alloc(&t, 5 + nk, hdr);
        if (rc == TRIKE_OK) {
            trike_table_set_numeric(t, 0);
            trike_table_set_numeric(t, 1);
            for (int q = 0; q < nk; q++)
                trike_table_set_numeric(t, 5 + q);
        }
        for (int i = 0; rc == TRIKE_OK && i < sw->ncrit; i++) {
            const trike_critical *c = &sw->crit[i];
            char cc[5 + TRIKE_MODES_MAX_SENS][96];
            const char *cells[5 + TRIKE_MODES_MAX_SENS];
            for (int q = 0; q < 5 + nk; q++)
                cells[q] = cc[q];
            for (int q = 0; q < nk; q++) {
                const double v = dudp[(size_t)i * nk + q];
                if (isfinite(v))
                    snprintf(cc[5 + q], sizeof cc[0], "%.6g", v);
                else
                    snprintf(cc[5 + q], sizeof cc[0], "-");
            }
            snprintf(cc[0], sizeof cc[0], "%.10g", c->speed);
            snprintf(cc[1], sizeof cc[1], "%.6g", c->speed * 3.6);
            snprintf(cc[2], sizeof cc[2], "%s", c->label);
            snprintf(cc[3], sizeof cc[3], "%s", trike_critical_kind_text(c->kind));
            snprintf(cc[4], sizeof cc[4], "%.6g %c %.6gi", creal(c->eigenvalue), cimag(c->eigenvalue) < 0 ? '-' : '+',
                     fabs(cimag(c->eigenvalue)));
            rc = trike_table_add_row(t, cells);
        }
        double ua = 0.0, ub = 0.0;
        if (rc == TRIKE_OK && sw->npts > 0) rc = trike_sweep_points(sw, 0, 1, &ua, NULL);
        if (rc == TRIKE_OK && sw->npts > 0) rc = trike_sweep_points(sw, sw->npts - 1, 1, &ub, NULL);
        if (rc == TRIKE_OK)
            fprintf(fp, "critical speeds over %.6g..%.6g m/s (%d speeds after refinement)%s\n",
                    ua, ub, sw->npts, sw->ncrit ? "" : ": none");
    }
    if (rc == TRIKE_OK && (fmt == TRIKE_FORMAT_CSV || sw->ncrit > 0))
        rc = trike_table_write(t, fmt, fp);
    trike_table_free(t);
    return rc;
}
