/* JSON output through libfyaml's emitter in JSON mode (private; io/json.h). Strings are
 * built as double-quoted YAML scalars so that a name such as "1" or "null" stays a string;
 * numbers are plain scalars in the shortest form that reads back exactly (trike/dtoa.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "io/json.h"
#include "trike/dtoa.h"
#include "trike/io.h"
#include "trike/status.h"

int trike_json_begin(trike_json *j)
{
    j->failed = 0;
    j->plain_keys = 0;
    j->doc = fy_document_create(NULL);
    return j->doc ? TRIKE_OK : TRIKE_ENOMEM;
}

static struct fy_node *check(trike_json *j, struct fy_node *n)
{
    if (!n)
        j->failed = 1;
    return n;
}

struct fy_node *trike_json_map(trike_json *j) { return check(j, fy_node_create_mapping(j->doc)); }
struct fy_node *trike_json_seq(trike_json *j) { return check(j, fy_node_create_sequence(j->doc)); }

struct fy_node *trike_json_null(trike_json *j)
{
    return check(j, fy_node_create_scalar(j->doc, "null", 4));
}

struct fy_node *trike_json_bool(trike_json *j, int v)
{
    return check(j, v ? fy_node_create_scalar(j->doc, "true", 4)
                      : fy_node_create_scalar(j->doc, "false", 5));
}

size_t trike_json_format_num(double v, char buf[40])
{
    if (!isfinite(v)) {
        memcpy(buf, "null", 5);
        return 4;
    }
    return trike_dtoa(v, buf); /* -0 as "-0" (valid JSON): it reads back as -0.0 */
}

struct fy_node *trike_json_num(trike_json *j, double v)
{
    if (!isfinite(v))
        return trike_json_null(j);
    char buf[40];
    trike_json_format_num(v, buf);
    return check(j, fy_node_create_scalar_copy(j->doc, buf, FY_NT));
}

struct fy_node *trike_json_int(trike_json *j, long v)
{
    return check(j, fy_node_create_scalarf(j->doc, "%ld", v));
}

struct fy_node *trike_json_num_or_inf(trike_json *j, double v)
{
    if (isinf(v))
        return trike_json_str(j, v > 0 ? "inf" : "-inf");
    return trike_json_num(j, v);
}

/* the code point of the UTF-8 sequence at p (its length in *len; a stray byte is itself) */
static unsigned long utf8_at(const unsigned char *p, int *len)
{
    if (p[0] >= 0xF0 && (p[1] & 0xC0) == 0x80 && (p[2] & 0xC0) == 0x80 && (p[3] & 0xC0) == 0x80) {
        *len = 4;
        return ((unsigned long)(p[0] & 7) << 18) | ((unsigned long)(p[1] & 63) << 12) | ((p[2] & 63u) << 6) | (p[3] & 63u);
    }
    if (p[0] >= 0xE0 && (p[1] & 0xC0) == 0x80 && (p[2] & 0xC0) == 0x80) {
        *len = 3;
        return ((p[0] & 15u) << 12) | ((p[1] & 63u) << 6) | (p[2] & 63u);
    }
    if (p[0] >= 0xC0 && (p[1] & 0xC0) == 0x80) {
        *len = 2;
        return ((p[0] & 31u) << 6) | (p[1] & 63u);
    }
    *len = 1;
    return p[0];
}

/* As libfyaml's emitter quotes in JSON mode, so that the streamed writers and the document
 * writers give the same bytes: a string without '"', '\' or a control character is written
 * as it is; one with any of them has those escaped (\b \t \n \f \r short, other controls
 * \u00XX) and with them DEL, U+0085, U+00A0, U+2028, U+2029 and U+FEFF as \uXXXX and code
 * points beyond U+FFFF as surrogate pairs, hex in upper case. */
size_t trike_json_quote(const char *s, char *buf, size_t cap)
{
    int plain = 1;
    for (const unsigned char *p = (const unsigned char *)s; *p && plain; p++)
        plain = !(*p == '"' || *p == '\\' || *p < 0x20);
    size_t k = 0;
    buf[k++] = '"';
    for (const unsigned char *p = (const unsigned char *)s; *p;) {
        int len;
        const unsigned long c = plain ? (unsigned long)(len = 1, *p) : utf8_at(p, &len);
        static const char shorts[] = "btnvfr"; /* 0x08 .. 0x0d; \v is not JSON's */
        if (plain) {
            buf[k++] = (char)*p;
        } else if (c == '"' || c == '\\') {
            buf[k++] = '\\';
            buf[k++] = (char)c;
        } else if (c >= 0x08 && c <= 0x0d && c != 0x0b) {
            buf[k++] = '\\';
            buf[k++] = shorts[c - 0x08];
        } else if (c < 0x20 || c == 0x7f || c == 0x85 || c == 0xa0 || c == 0x2028 || c == 0x2029 || c == 0xfeff) {
            k += (size_t)snprintf(buf + k, cap - k, "\\u%04lX", c);
        } else if (c > 0xffff) {
            const unsigned long v = c - 0x10000;
            k += (size_t)snprintf(buf + k, cap - k, "\\u%04lX\\u%04lX", 0xD800 + (v >> 10), 0xDC00 + (v & 0x3ff));
        } else {
            memcpy(buf + k, p, (size_t)len);
            k += (size_t)len;
        }
        p += len;
    }
    buf[k++] = '"';
    buf[k] = '\0';
    return k;
}

struct fy_node *trike_json_str(trike_json *j, const char *s)
{
    size_t cap = 6 * strlen(s) + 3;
    char *buf = malloc(cap);
    if (!buf) {
        j->failed = 1;
        return NULL;
    }
    size_t k = trike_json_quote(s, buf, cap);
    /* the document keeps (and later frees) the source text of the nodes it builds */
    return check(j, fy_node_build_from_malloc_string(j->doc, buf, k));
}

struct fy_node *trike_json_complex(trike_json *j, double complex z)
{
    struct fy_node *s = trike_json_seq(j);
    trike_json_push(j, s, trike_json_num(j, creal(z)));
    trike_json_push(j, s, trike_json_num(j, cimag(z)));
    return s;
}

static void drop(struct fy_node *n)
{
    if (n)
        fy_node_free(n);
}

/* A node that cannot be attached is freed at once, so that a failure (out of memory) midway
 * leaves no orphan behind: a document frees only the nodes in its tree. */
void trike_json_put(trike_json *j, struct fy_node *map, const char *key, struct fy_node *v)
{
    if (!map || !v) {
        j->failed = 1;
        drop(v);
        return;
    }
    struct fy_node *k = j->plain_keys ? check(j, fy_node_create_scalar_copy(j->doc, key, FY_NT)) : trike_json_str(j, key);
    if (!k || fy_node_mapping_append(map, k, v) != 0) {
        j->failed = 1;
        drop(k);
        drop(v);
    }
}

void trike_json_push(trike_json *j, struct fy_node *seq, struct fy_node *v)
{
    if (!seq || !v || fy_node_sequence_append(seq, v) != 0) {
        j->failed = 1;
        drop(v);
    }
}

void trike_json_abort(trike_json *j)
{
    if (j->doc)
        fy_document_destroy(j->doc);
    j->doc = NULL;
}

void trike_json_discard(trike_json *j, struct fy_node *root)
{
    drop(root); /* not in the document's tree yet: the document would not free it */
    trike_json_abort(j);
}

int trike_json_finish(trike_json *j, struct fy_node *root, FILE *fp)
{
    int rc = TRIKE_OK;
    if (j->failed || !root || fy_document_set_root(j->doc, root) != 0) {
        drop(root);
        rc = TRIKE_ENOMEM;
    }
    else if (fy_emit_document_to_fp(j->doc, FYECF_MODE_JSON | FYECF_WIDTH_INF | FYECF_INDENT_2, fp) != 0)
        rc = TRIKE_EIO;
    trike_json_abort(j);
    return rc;
}

int trike_json_finish_yaml(trike_json *j, struct fy_node *root, FILE *fp)
{
    int rc = TRIKE_OK;
    if (j->failed || !root || fy_document_set_root(j->doc, root) != 0) {
        drop(root);
        rc = TRIKE_ENOMEM;
    } else if (fy_emit_document_to_fp(j->doc, FYECF_MODE_BLOCK | FYECF_WIDTH_INF | FYECF_INDENT_2, fp) != 0) {
        rc = TRIKE_EIO;
    }
    trike_json_abort(j);
    return rc;
}

/* ---- streamed JSON, in the emitter's layout ------------------------------------------------ */

static const char json_spaces[] = "                                "; /* 16 levels */

void trike_json_write_indent(FILE *fp, int level)
{
    fwrite(json_spaces, 1, (size_t)(2 * (level < 16 ? level : 16)), fp);
}

int trike_json_write_string(FILE *fp, const char *str)
{
    const size_t cap = 6 * strlen(str) + 3;
    char small[256], *buf = cap <= sizeof small ? small : malloc(cap);
    if (!buf)
        return TRIKE_ENOMEM;
    fwrite(buf, 1, trike_json_quote(str, buf, cap), fp);
    if (buf != small)
        free(buf);
    return TRIKE_OK;
}

int trike_json_write_key(FILE *fp, int level, const char *key)
{
    trike_json_write_indent(fp, level);
    int rc = trike_json_write_string(fp, key);
    fputs(": ", fp);
    return rc;
}

/* "[", the values one a line at level + 1, and "]" at level (or "[]") */
static void write_array_body(FILE *fp, int level, size_t n, double (*get)(const void *ctx, size_t k),
                             const void *ctx, int or_inf)
{
    if (n == 0) {
        fputs("[]", fp);
        return;
    }
    fputs("[\n", fp);
    char line[128];
    const size_t ind = (size_t)(2 * (level + 1 < 16 ? level + 1 : 16));
    memcpy(line, json_spaces, ind);
    for (size_t k = 0; k < n; k++) {
        const double v = get(ctx, k);
        size_t len = ind;
        if (or_inf && isinf(v)) {
            const char *s = v > 0 ? "\"inf\"" : "\"-inf\"";
            memcpy(line + len, s, strlen(s));
            len += strlen(s);
        } else {
            len += trike_json_format_num(v, line + len);
        }
        if (k + 1 < n)
            line[len++] = ',';
        line[len++] = '\n';
        fwrite(line, 1, len, fp);
    }
    trike_json_write_indent(fp, level);
    fputc(']', fp);
}

void trike_json_write_array(FILE *fp, int level, size_t n, double (*get)(const void *ctx, size_t k),
                            const void *ctx, int or_inf, int last)
{
    write_array_body(fp, level, n, get, ctx, or_inf);
    fputs(last ? "\n" : ",\n", fp);
}

/* ---- trike_jw ------------------------------------------------------------------------------ */

void trike_jw_init(trike_jw *w, FILE *fp)
{
    memset(w, 0, sizeof *w);
    w->fp = fp;
}

/* before a value or a key: the separator and the indent, unless a key has just been written */
static void jw_item(trike_jw *w)
{
    if (w->keyed) {
        w->keyed = 0;
        return;
    }
    const int l = w->level < TRIKE_JW_DEPTH ? w->level : TRIKE_JW_DEPTH - 1;
    if (w->level > 0)
        fputs(w->count[l] ? ",\n" : "\n", w->fp);
    w->count[l]++;
    trike_json_write_indent(w->fp, w->level);
}

void trike_jw_key(trike_jw *w, const char *key)
{
    jw_item(w);
    trike_json_write_string(w->fp, key);
    fputs(": ", w->fp);
    w->keyed = 1;
}

void trike_jw_open(trike_jw *w, char bracket)
{
    jw_item(w);
    fputc(bracket, w->fp);
    w->level++;
    if (w->level < TRIKE_JW_DEPTH)
        w->count[w->level] = 0;
}

void trike_jw_close(trike_jw *w, char bracket)
{
    const int empty = w->level < TRIKE_JW_DEPTH && w->count[w->level] == 0;
    w->level--;
    if (!empty) {
        fputc('\n', w->fp);
        trike_json_write_indent(w->fp, w->level);
    }
    fputc(bracket, w->fp);
}

void trike_jw_num(trike_jw *w, double v)
{
    char buf[40];
    jw_item(w);
    fwrite(buf, 1, trike_json_format_num(v, buf), w->fp);
}

void trike_jw_num_or_inf(trike_jw *w, double v)
{
    if (isinf(v))
        trike_jw_str(w, v > 0 ? "inf" : "-inf");
    else
        trike_jw_num(w, v);
}

void trike_jw_complex(trike_jw *w, double complex z)
{
    trike_jw_open(w, '[');
    trike_jw_num(w, creal(z));
    trike_jw_num(w, cimag(z));
    trike_jw_close(w, ']');
}

void trike_jw_str(trike_jw *w, const char *s)
{
    jw_item(w);
    trike_json_write_string(w->fp, s);
}

void trike_jw_bool(trike_jw *w, int v)
{
    jw_item(w);
    fputs(v ? "true" : "false", w->fp);
}

void trike_jw_num_array(trike_jw *w, size_t n, double (*get)(const void *ctx, size_t k), const void *ctx,
                        int or_inf)
{
    jw_item(w);
    write_array_body(w->fp, w->level, n, get, ctx, or_inf);
}

void trike_jw_end(trike_jw *w)
{
    fputc('\n', w->fp);
}

void trike_json_channel(trike_json *j, struct fy_node *o, const trike_channel_info *ch)
{
    trike_json_put(j, o, "speed", trike_json_num(j, ch->speed));
    trike_json_put(j, o, "input", trike_json_str(j, ch->input_name));
    trike_json_put(j, o, "output", trike_json_str(j, ch->output_name));
    if (ch->loop_law && ch->loop_law[0])
        trike_json_put(j, o, "loop", trike_json_str(j, ch->loop_law));
}
