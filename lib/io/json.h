/* Private: building JSON documents with libfyaml and emitting them (DESIGN.md keys). */
#ifndef TRIKE_IO_JSON_H
#define TRIKE_IO_JSON_H

#include <complex.h>
#include <stdio.h>
#include <libfyaml.h>

typedef struct trike_json {
    struct fy_document *doc;
    int failed; /* set by any helper that could not allocate */
    int plain_keys; /* YAML output: keys as plain scalars */
} trike_json;

int trike_json_begin(trike_json *j); /* TRIKE_ENOMEM */
struct fy_node *trike_json_map(trike_json *j);
struct fy_node *trike_json_seq(trike_json *j);
/* a number in shortest round-trip form (trike_dtoa), or null when not finite */
struct fy_node *trike_json_num(trike_json *j, double v);
/* v as trike_json_num writes it (the shortest form that reads back exactly; null if not
 * finite); returns the length */
size_t trike_json_format_num(double v, char buf[40]);
/* s as a JSON string with its quotes into buf (cap >= 6 strlen(s) + 3); returns its length */
size_t trike_json_quote(const char *s, char *buf, size_t cap);
struct fy_node *trike_json_int(trike_json *j, long v);
/* a number, or the string "inf"/"-inf" for infinities, null for NaN */
struct fy_node *trike_json_num_or_inf(trike_json *j, double v);
struct fy_node *trike_json_str(trike_json *j, const char *s);
struct fy_node *trike_json_bool(trike_json *j, int v);
struct fy_node *trike_json_null(trike_json *j);
struct fy_node *trike_json_complex(trike_json *j, double complex z); /* [re, im] */
void trike_json_put(trike_json *j, struct fy_node *map, const char *key, struct fy_node *v);
void trike_json_push(trike_json *j, struct fy_node *seq, struct fy_node *v);
/* the members "speed", "input", "output" of a channel's result (tf, margins) into o */
struct trike_channel_info;
void trike_json_channel(trike_json *j, struct fy_node *o, const struct trike_channel_info *ch);
/* Emits root as the document and releases it. TRIKE_ENOMEM if a helper failed, TRIKE_EIO. */
int trike_json_finish(trike_json *j, struct fy_node *root, FILE *fp);
void trike_json_abort(trike_json *j);
/* Abandons a document and the root built for it (not yet its root, so not freed with it). */
void trike_json_discard(trike_json *j, struct fy_node *root);
/* The same document emitted as block-style YAML. */
int trike_json_finish_yaml(trike_json *j, struct fy_node *root, FILE *fp);

/* JSON written as it is produced, in the emitter's layout (two spaces an indent level, one
 * value a line), for results too long to build as a document: an indent; a quoted key and
 * ": "; a quoted string; an array of n numbers get(ctx, k) from level (null where not finite; with or_inf the
 * strings "inf"/"-inf" for infinities), followed by "," unless last, and a line end. */
void trike_json_write_indent(FILE *fp, int level);
int trike_json_write_key(FILE *fp, int level, const char *key);  /* TRIKE_ENOMEM for a long key */
int trike_json_write_string(FILE *fp, const char *s);             /* a quoted string; the same */
void trike_json_write_array(FILE *fp, int level, size_t n, double (*get)(const void *ctx, size_t k),
                            const void *ctx, int or_inf, int last);

/* A JSON document written as it goes, in the emitter's layout: values and members are
 * separated and indented by the writer, so a caller only opens, names and closes. Nesting
 * to TRIKE_JW_DEPTH levels (deeper is written without indentation). */
#define TRIKE_JW_DEPTH 32
typedef struct trike_jw {
    FILE *fp;
    int level, keyed; /* keyed: a member's key is written, its value is next */
    int count[TRIKE_JW_DEPTH];
} trike_jw;
void trike_jw_init(trike_jw *w, FILE *fp);
void trike_jw_key(trike_jw *w, const char *key); /* the next member of an object */
void trike_jw_open(trike_jw *w, char bracket);   /* '{' or '[' */
void trike_jw_close(trike_jw *w, char bracket);  /* '}' or ']' */
void trike_jw_num(trike_jw *w, double v);        /* null where not finite */
void trike_jw_num_or_inf(trike_jw *w, double v); /* "inf"/"-inf" strings for infinities */
void trike_jw_complex(trike_jw *w, double complex z); /* [re, im] */
void trike_jw_str(trike_jw *w, const char *s);
void trike_jw_bool(trike_jw *w, int v);
/* n numbers get(ctx, k) as an array, one a line (or_inf: as trike_json_write_array) */
void trike_jw_num_array(trike_jw *w, size_t n, double (*get)(const void *ctx, size_t k), const void *ctx,
                        int or_inf);
void trike_jw_end(trike_jw *w); /* the document's final line end */

#endif
