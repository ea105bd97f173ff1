/* trike/1 YAML documents through libfyaml (private; see io/yaml.h).
 *
 * libfyaml prints its own diagnostics unless given a diagnostic object: here its output goes
 * to capture_diag, and the first error becomes the trike_diag (its collect-errors mode leaks).
 * check_text refuses, before libfyaml sees them, the inputs it hangs, leaks or crashes on. Node
 * locations come from the start mark of the node's first scalar token (libfyaml 0.7 has no
 * start mark for collections); marks are 0-based, trike's lines and columns 1-based.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include "io/yaml.h"
#include "linalg/bigmem.h"
#include "io/yaml_lift.h"
#include "trike/io.h"

static void diag_set(trike_diag *d, const char *file, int line, int col, const char *msg)
{
    if (!d)
        return;
    snprintf(d->file, sizeof d->file, "%s", file ? file : "");
    d->line = line;
    d->column = col;
    snprintf(d->message, sizeof d->message, "%s", msg);
    /* one line: fold any newline the message may carry */
    for (char *p = d->message; *p; p++)
        if (*p == '\n' || *p == '\r')
            *p = ' ';
}

/* libfyaml's diagnostics arrive as text, "<source>:LINE:COL: error: MESSAGE", followed by
 * the offending source line; the first error is kept. (Its collect-errors mode is not used:
 * libfyaml 0.7 leaks the collected messages.) */
struct diag_capture {
    int got, line, col;
    char msg[400];
};

static int all_digits(const char *s)
{
    if (!*s)
        return 0;
    for (; *s; s++)
        if (*s < '0' || *s > '9')
            return 0;
    return 1;
}

static void capture_diag(struct fy_diag *d, void *user, const char *buf, size_t len)
{
    (void)d;
    struct diag_capture *c = user;
    char text[600];
    if (c->got || len == 0)
        return;
    if (len >= sizeof text)
        len = sizeof text - 1;
    memcpy(text, buf, len);
    text[len] = '\0';
    char *tag = strstr(text, ": error: ");
    if (!tag)
        return;
    *tag = '\0';
    char *msg = tag + 9, *nl = strchr(msg, '\n');
    if (nl)
        *nl = '\0';
    /* LINE and COL are the last two ':'-separated fields before the tag. A chunk without
       them, or without a message, is not an error's first line: libfyaml writes a warning's
       source text (a directive holding ": error: ") in chunks of its own, and the fuzzer
       found that taken for an error with an empty message. */
    char *c2 = strrchr(text, ':');
    char *c1 = c2 ? (*c2 = '\0', strrchr(text, ':')) : NULL;
    if (!c1 || !msg[0] || !all_digits(c1 + 1) || !all_digits(c2 + 1))
        return;
    c->line = atoi(c1 + 1);
    c->col = atoi(c2 + 1);
    snprintf(c->msg, sizeof c->msg, "%s", msg);
    c->got = 1;
}

int trike_yaml_read_all(const char *file, char **out, size_t *len, char *msg, size_t msize)
{
    *out = NULL;
    *len = 0;
    const int is_stdin = !strcmp(file, "-") || !strcmp(file, "/dev/stdin");
    FILE *fp = is_stdin ? stdin : fopen(file, "rb");
    if (!fp) {
        snprintf(msg, msize, "cannot open %s: %s", strstr(file, ".json") ? "file" : "model file", strerror(errno));
        return TRIKE_EIO;
    }
    size_t cap = 0, n = 0;
    char *buf = NULL;
    int rc = TRIKE_OK;
    /* a regular file: its size at once (growing by doubling copied a 40 MB model's text 10
       times); a pipe or a file that grows: by doubling */
    struct stat st;
    if (!is_stdin && fstat(fileno(fp), &st) == 0 && S_ISREG(st.st_mode) && st.st_size >= 0 &&
        (size_t)st.st_size < TRIKE_YAML_MAX_BYTES && (buf = trike_big_alloc((size_t)st.st_size + 2)) != NULL)
        cap = (size_t)st.st_size + 2;
    for (;;) {
        if (n + 1 >= cap) {
            size_t ncap = cap ? 2 * cap : 65536;
            if (ncap > TRIKE_YAML_MAX_BYTES + 1) {
                if (n >= TRIKE_YAML_MAX_BYTES) {
                    snprintf(msg, msize, "the file is larger than %zu bytes", TRIKE_YAML_MAX_BYTES);
                    rc = TRIKE_EIO;
                    break;
                }
                ncap = TRIKE_YAML_MAX_BYTES + 1;
            }
            char *nb = realloc(buf, ncap);
            if (!nb) {
                snprintf(msg, msize, "out of memory");
                rc = TRIKE_ENOMEM;
                break;
            }
            buf = nb;
            cap = ncap;
        }
        size_t got = fread(buf + n, 1, cap - 1 - n, fp);
        const int nul = got > 0 && memchr(buf + n, 0, got) != NULL;
        n += got;
        if (nul) /* not text: refused at its first NUL (check_text), not after 1 GiB of /dev/zero */
            break;
        if (got == 0) {
            if (ferror(fp)) {
                snprintf(msg, msize, "cannot read the file: %s", errno == EISDIR ? "it is a directory" : strerror(errno));
                rc = TRIKE_EIO;
            }
            break;
        }
    }
    if (!is_stdin)
        fclose(fp);
    if (rc != TRIKE_OK) {
        free(buf);
        return rc;
    }
    buf[n] = '\0';
    *out = buf;
    *len = n;
    return TRIKE_OK;
}

/* the bytes a YAML parser is given: text, valid UTF-8, no directives (libfyaml 0.7 spins
   forever in its directive scanner on "%\x97"); 0 or the 1-based line and column of the
   first offence with its message */
#define TRIKE_YAML_MAX_TAB_WIDTH 256

static int check_text(const char *t, size_t len, int *line, int *col, const char **why)
{
    int ln = 1, cl = 1, bol = 1;
    int width = 0, tab_col = 0; /* the line's width with tabs expanded (to 8), its first tab */
    for (size_t i = 0; i <= len;) {
        /* a run of plain ASCII (printable, no quote, '%' or tab), which needs only counting: most of
           a large model's text, numbers */
        size_t j = i;
        while (j < len && (unsigned char)t[j] >= 0x20 && (unsigned char)t[j] < 0x7F && t[j] != '\'' && t[j] != '%')
            j++;
        if (j > i) {
            width += (int)(j - i);
            cl += (int)(j - i);
            bol = 0;
            i = j;
            continue;
        }
        const unsigned char c = i < len ? (unsigned char)t[i] : '\n';
        /* libfyaml 0.7.12 writes past a buffer (a crash) showing an error in lines of several
           hundred columns that hold tabs (found by tests/fuzz/fuzz_model): such a line is
           refused at its first tab */
        if (c == '\n' && tab_col && width > TRIKE_YAML_MAX_TAB_WIDTH) {
            *line = ln;
            *col = tab_col;
            *why = "a tab in a line wider than 256 columns (libfyaml 0.7.12 can crash on it): indent and "
                   "separate with spaces";
            return 1;
        }
        if (c == '\n')
            width = tab_col = 0;
        else if (c == '\t') {
            tab_col = tab_col ? tab_col : cl;
            width = (width / 8 + 1) * 8;
        } else if ((c & 0xC0) != 0x80) {
            width++;
        }
        if (i == len)
            break;
        int extra = c < 0x80 ? 0 : (c & 0xE0) == 0xC0 ? 1 : (c & 0xF0) == 0xE0 ? 2 : (c & 0xF8) == 0xF0 ? 3 : -1;
        *line = ln;
        *col = cl;
        if (c == 0) {
            *why = "a NUL byte: this is not a text file";
            return 1;
        }
        if (bol && c == '%') {
            *why = "YAML directives (lines starting with '%') are not supported in trike files";
            return 1;
        }
        /* libfyaml 0.7.12 loses memory formatting a single-quoted scalar with adjacent escaped
           quotes ('a''''b', found by tests/fuzz/fuzz_model): no trike text needs four in a row */
        if (c == '\'' && i + 3 < len && t[i + 1] == '\'' && t[i + 2] == '\'' && t[i + 3] == '\'') {
            *why = "four single quotes in a row (libfyaml 0.7.12 mishandles them): write the text another way";
            return 1;
        }
        if (extra < 0 || (extra == 1 && c < 0xC2) || i + (size_t)extra >= len + (extra ? 0 : 1)) {
            *why = "not valid UTF-8 text";
            return 1;
        }
        for (int k = 1; k <= extra; k++)
            if (i + (size_t)k >= len || ((unsigned char)t[i + k] & 0xC0) != 0x80) {
                *why = "not valid UTF-8 text";
                return 1;
            }
        /* a lone CR ends a line for YAML too: "\r%" sent libfyaml 0.7 into its directive
           scanner for good (fuzz_model, tests/fuzz/corpus/model/model-timeout-eb5ca6e5) */
        bol = c == '\n' || c == '\r';
        if (c == '\n') {
            ln++;
            cl = 1;
        } else {
            cl++;
        }
        i += 1 + (size_t)extra;
    }
    return 0;
}

static int open_text(trike_yaml *y, const char *file, const char *text, size_t len, int lift, trike_diag *diag);
/* a mapping's scalar key, for sorting: its text and length */
typedef struct {
    const char *s;
    size_t len;
    struct fy_node *key;
    size_t pos; /* its place in the text: the later of two equal keys is the one reported */
} key_ref;

static int key_cmp(const void *a, const void *b)
{
    const key_ref *x = a, *y = b;
    if (x->len != y->len)
        return x->len < y->len ? -1 : 1;
    const int c = memcmp(x->s, y->s, x->len);
    return c ? c : (x->pos > y->pos) - (x->pos < y->pos);
}

/* Every mapping's keys distinct, in O(k log k) a mapping (sorted, then neighbours compared);
 * the duplicate that comes first in the text is reported where it stands, "duplicate key", as
 * libfyaml did.
 * Walked with a stack of its own: a deep document does not deepen the C stack. */
static int dup_keys(struct fy_node *root, const char *file, trike_diag *diag)
{
    size_t cap = 64, top = 0;
    struct fy_node **stack = malloc(cap * sizeof *stack);
    if (!stack)
        return diag_set(diag, file, 0, 0, "out of memory"), TRIKE_ENOMEM;
    stack[top++] = root;
    int rc = TRIKE_OK;
    struct fy_node *dup = NULL; /* the duplicate that comes first in the text */
    size_t dup_pos = 0;
    while (rc == TRIKE_OK && top > 0) {
        struct fy_node *n = stack[--top];
        const enum fy_node_type t = fy_node_get_type(n);
        const int count = t == FYNT_MAPPING ? fy_node_mapping_item_count(n) : t == FYNT_SEQUENCE ? fy_node_sequence_item_count(n) : 0;
        if (count <= 0)
            continue;
        if (top + (size_t)count > cap) { /* room for the children */
            size_t nc = cap;
            while (top + (size_t)count > nc)
                nc *= 2;
            struct fy_node **ns = realloc(stack, nc * sizeof *ns);
            if (!ns) {
                rc = TRIKE_ENOMEM;
                diag_set(diag, file, 0, 0, "out of memory");
                break;
            }
            stack = ns;
            cap = nc;
        }
        /* by the iterators: get_by_index walks the list from its start each call */
        if (t == FYNT_SEQUENCE) {
            void *it = NULL;
            for (struct fy_node *c; (c = fy_node_sequence_iterate(n, &it));)
                stack[top++] = c;
            continue;
        }
        key_ref *keys = malloc((size_t)count * sizeof *keys);
        if (!keys) {
            rc = TRIKE_ENOMEM;
            diag_set(diag, file, 0, 0, "out of memory");
            break;
        }
        int nk = 0, i = 0;
        void *it = NULL;
        for (struct fy_node_pair *p; (p = fy_node_mapping_iterate(n, &it)); i++) {
            struct fy_node *k = fy_node_pair_key(p), *v = fy_node_pair_value(p);
            if (v)
                stack[top++] = v;
            size_t len = 0; /* an alias key is its anchor's node, not its name: left out */
            const char *ks = k && fy_node_get_type(k) == FYNT_SCALAR && !fy_node_is_alias(k) ? fy_node_get_scalar(k, &len) : NULL;
            struct fy_token *tok = ks ? fy_node_get_scalar_token(k) : NULL;
            const struct fy_mark *m = tok ? fy_token_start_mark(tok) : NULL;
            if (ks)
                keys[nk++] = (key_ref){ks, len, k, m ? m->input_pos : (size_t)i};
        }
        qsort(keys, (size_t)nk, sizeof *keys, key_cmp);
        for (int i = 1; i < nk; i++) /* the first duplicate in the text, wherever it lies */
            if (keys[i].len == keys[i - 1].len && !memcmp(keys[i].s, keys[i - 1].s, keys[i].len) &&
                (!dup || keys[i].pos < dup_pos)) {
                dup = keys[i].key;
                dup_pos = keys[i].pos;
            }
        free(keys);
    }
    free(stack);
    if (rc == TRIKE_OK && dup) {
        struct fy_token *tok = fy_node_get_scalar_token(dup);
        const struct fy_mark *m = tok ? fy_token_start_mark(tok) : NULL;
        const enum fy_node_style st = fy_node_get_style(dup); /* a quoted key: at its quote */
        const int q = st == FYNS_SINGLE_QUOTED || st == FYNS_DOUBLE_QUOTED;
        diag_set(diag, file, m ? m->line + 1 : 0, m ? m->column + 1 - q : 0, "duplicate key");
        rc = TRIKE_EPARSE;
    }
    return rc;
}

static int parse(trike_yaml *y, const char *text, size_t len);

int trike_yaml_open(trike_yaml *y, const char *file, const char *text, size_t len,
                    trike_diag *diag)
{
    return open_text(y, file, text, len, 0, diag);
}

int trike_yaml_open_model(trike_yaml *y, const char *file, const char *text, size_t len,
                          trike_diag *diag)
{
    return open_text(y, file, text, len, 1, diag);
}

static void unlift(trike_yaml *y)
{
    trike_yaml_lift_free(y->lift, y->nlift);
    free(y->mod);
    y->lift = NULL;
    y->mod = NULL;
    y->nlift = 0;
}

static int open_text(trike_yaml *y, const char *file, const char *text, size_t len, int lift, trike_diag *diag)
{
    memset(y, 0, sizeof *y);
    y->file = file;
    y->diag = diag;
    if (!text) {
        char msg[300];
        int rc = trike_yaml_read_all(file, &y->buf, &len, msg, sizeof msg);
        if (rc != TRIKE_OK) {
            const int at = strstr(msg, "it is a directory") != NULL; /* a directory is there: its 1:1 */
            diag_set(diag, file, at, at, msg);
            return rc;
        }
        text = y->buf;
    }
    y->len = len;
    {
        int line = 0, col = 0;
        const char *why = NULL;
        if (len == 0 || check_text(text, len, &line, &col, &why)) {
            diag_set(diag, file, len ? line : 1, len ? col : 1, len ? why : "the file is empty");
            free(y->buf);
            y->buf = NULL;
            return len ? TRIKE_EPARSE : TRIKE_EMODEL;
        }
    }
    y->text = text;
    if (lift && trike_yaml_lift_scan(text, len, &y->mod, &y->lift, &y->nlift) != TRIKE_OK) {
        diag_set(diag, file, 0, 0, "out of memory");
        trike_yaml_close(y);
        return TRIKE_ENOMEM;
    }
    int rc = TRIKE_OK;
    if (y->mod) { /* lifted: should the text not parse so, it is parsed as it is (and fails there) */
        rc = parse(y, y->mod, len);
        if (rc != TRIKE_OK && rc != TRIKE_ENOMEM) {
            unlift(y);
            if (diag)
                memset(diag, 0, sizeof *diag);
        }
    }
    if (!y->mod)
        rc = parse(y, text, len);
    if (rc != TRIKE_OK)
        trike_yaml_close(y);
    return rc;
}

/* text into y->doc and y->root, failures into y->diag */
static int parse(trike_yaml *y, const char *text, size_t len)
{
    const char *file = y->file;
    trike_diag *diag = y->diag;
    struct diag_capture cap = {0};
    struct fy_diag_cfg dc;
    fy_diag_cfg_default(&dc);
    dc.fp = NULL;
    dc.output_fn = capture_diag;
    dc.user = &cap;
    dc.colorize = false;
    dc.show_source = false;
    dc.show_type = true;
    dc.show_module = false;
    dc.show_position = true;
    dc.source_width = dc.position_width = dc.type_width = dc.module_width = 0;
    struct fy_diag *fyd = fy_diag_create(&dc);
    if (!fyd) {
        diag_set(diag, file, 0, 0, "out of memory");
        return TRIKE_ENOMEM;
    }
    struct fy_parse_cfg pc;
    memset(&pc, 0, sizeof pc);
    /* duplicate keys are trike's own check (dup_keys): libfyaml's compares every key with every
       other, and a flow mapping of 870 KB took more than 120 s (issue 29 item 16) */
    pc.flags = FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2 | FYPCF_ALLOW_DUPLICATE_KEYS;
    pc.diag = fyd;
    /* one document: a second one (after a "---") is refused where it starts, not dropped; a
       document end marker "..." alone stays allowed */
    struct fy_parser *fyp = fy_parser_create(&pc);
    int rc = TRIKE_OK;
    if (!fyp || fy_parser_set_string(fyp, text, len) != 0) {
        diag_set(diag, file, 0, 0, "out of memory");
        rc = TRIKE_ENOMEM;
    }
    y->doc = rc == TRIKE_OK ? fy_parse_load_document(fyp) : NULL;
    if (y->doc) {
        struct fy_document *second = fy_parse_load_document(fyp);
        if (second || fy_parser_get_stream_error(fyp)) {
            const struct fy_mark *m =
                second ? fy_document_state_start_mark(fy_document_get_document_state(second)) : NULL;
            if (m)
                diag_set(diag, file, m->line + 1, m->column + 1,
                         "a second YAML document: a model file or baseline holds one (remove the '---' and what follows)");
            else if (cap.got)
                diag_set(diag, file, cap.line, cap.col, cap.msg);
            else
                diag_set(diag, file, 0, 0, "a second YAML document: a model file or baseline holds one");
            rc = TRIKE_EPARSE;
        }
        if (second)
            fy_parse_document_destroy(fyp, second);
    }
    if (rc != TRIKE_OK) {
    } else if (!y->doc) {
        if (cap.got)
            diag_set(diag, file, cap.line, cap.col, cap.msg);
        else
            diag_set(diag, file, 0, 0, "YAML syntax error");
        rc = TRIKE_EPARSE;
    } else {
        y->root = fy_document_root(y->doc);
        if (y->root && (rc = dup_keys(y->root, file, diag)) != TRIKE_OK) {
        } else if (!y->root || fy_node_get_type(y->root) != FYNT_MAPPING) {
            diag_set(diag, file, 1, 1, "a trike model file is a YAML mapping (format: trike/1, kind: ...)");
            rc = TRIKE_EMODEL;
        }
    }
    fy_diag_unref(fyd);
    if (rc != TRIKE_OK && y->doc) {
        fy_parse_document_destroy(fyp, y->doc);
        y->doc = NULL;
    }
    fy_parser_destroy(fyp);
    if (rc != TRIKE_OK && y->doc) {
        fy_document_destroy(y->doc);
        y->doc = NULL;
        y->root = NULL;
    }
    return rc;
}

void trike_yaml_close(trike_yaml *y)
{
    if (y->doc)
        fy_document_destroy(y->doc);
    y->doc = NULL;
    unlift(y);
    free(y->buf);
    y->buf = NULL;
    y->root = NULL;
}

/* index of the override whose value subtree holds n, or -1 */
static int override_of(const trike_yaml *y, struct fy_node *n)
{
    for (; n; n = fy_node_get_parent(n))
        for (size_t k = 0; k < y->nov; k++)
            if (y->ov_node[k] == n)
                return (int)k;
    return -1;
}

/* the lifted matrix that node n stands for, or NULL: the double-quoted string at its bytes,
   from start to end, in the file's own text. A --set value is a document of its own whose
   marks count from its own start: C='<5566 blanks>"abc"' sat at a lifted K's offset and
   took its values (issue 29 item 7). */
static const trike_yaml_lift *lifted_scalar(const trike_yaml *y, struct fy_node *n, int block);

static const trike_yaml_lift *lifted(const trike_yaml *y, struct fy_node *n)
{
    if (!y->nlift || !n)
        return NULL;
    /* a block matrix: a one-item block sequence of its placeholder */
    if (fy_node_get_type(n) == FYNT_SEQUENCE && fy_node_sequence_item_count(n) == 1 && override_of(y, n) < 0)
        return lifted_scalar(y, fy_node_sequence_get_by_index(n, 0), 1);
    return lifted_scalar(y, n, 0);
}

static const trike_yaml_lift *lifted_scalar(const trike_yaml *y, struct fy_node *n, int block)
{
    if (!n || fy_node_get_type(n) != FYNT_SCALAR || fy_node_get_style(n) != FYNS_DOUBLE_QUOTED ||
        override_of(y, n) >= 0)
        return NULL;
    struct fy_token *tok = fy_node_get_scalar_token(n);
    const struct fy_mark *m = tok ? fy_token_start_mark(tok) : NULL, *e = tok ? fy_token_end_mark(tok) : NULL;
    if (!m || !e || m->input_pos == 0)
        return NULL;
    const size_t at = m->input_pos - 1; /* the opening quote */
    size_t lo = 0, hi = y->nlift;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if (y->lift[mid].at < at)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < y->nlift && y->lift[lo].at == at && e->input_pos + 1 == y->lift[lo].end && y->lift[lo].block == block
               ? &y->lift[lo]
               : NULL;
}

/* the 1-based line and column of byte pos of the text, counted as libfyaml counts them:
   characters, not bytes, and a line break of LF, CR LF or a lone CR */
static void where_pos(const trike_yaml *y, size_t pos, int *line, int *column)
{
    int l = 1, c = 1;
    for (size_t i = 0; i < pos && i < y->len; i++) {
        const unsigned char b = (unsigned char)y->text[i];
        if (b == '\n' || (b == '\r' && (i + 1 >= y->len || y->text[i + 1] != '\n'))) {
            l++;
            c = 1;
        } else if (b != '\r' && (b & 0xC0) != 0x80) {
            c++;
        }
    }
    *line = l;
    *column = c;
}

void trike_yaml_where(const trike_yaml *y, struct fy_node *n, int *line, int *column)
{
    *line = *column = 0;
    const trike_yaml_lift *lf = lifted(y, n);
    if (lf) { /* where its first number is, as for a matrix of nodes */
        where_pos(y, lf->first, line, column);
        return;
    }
    for (struct fy_node *start = n; start; start = fy_node_get_parent(start)) {
        struct fy_node *c = start;
        while (c) {
            enum fy_node_type t = fy_node_get_type(c);
            if (t == FYNT_SCALAR) {
                struct fy_token *tok = fy_node_get_scalar_token(c);
                const struct fy_mark *m = tok ? fy_token_start_mark(tok) : NULL;
                if (m) {
                    *line = m->line + 1;
                    *column = m->column + 1;
                    return;
                }
                break;
            } else if (t == FYNT_SEQUENCE) {
                c = fy_node_sequence_item_count(c) > 0 ? fy_node_sequence_get_by_index(c, 0) : NULL;
            } else {
                struct fy_node_pair *p =
                    fy_node_mapping_item_count(c) > 0 ? fy_node_mapping_get_by_index(c, 0) : NULL;
                c = p ? fy_node_pair_key(p) : NULL;
            }
        }
    }
}

int trike_yaml_fail(trike_yaml *y, struct fy_node *at, int status, const char *fmt, ...)
{
    if (!y->diag)
        return status;
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    int k = at ? override_of(y, at) : -1;
    if (k >= 0) {
        char where[256];
        snprintf(where, sizeof where, "--set %s=%s", y->ov[k].key, y->ov[k].value);
        diag_set(y->diag, where, 0, 0, msg);
    } else {
        int line = 0, col = 0;
        if (at)
            trike_yaml_where(y, at, &line, &col);
        diag_set(y->diag, y->file, line, col, msg);
    }
    return status;
}

/* The pair of map whose key is the plain text key. libfyaml's lookup_pair_by_string parses
 * its argument as YAML (so "a: b" is a mapping that matches nothing) and leaks memory when it
 * does (found by tests/fuzz/fuzz_set): the keys are compared as text here. */
static struct fy_node_pair *pair_of(struct fy_node *map, const char *key)
{
    const size_t klen = strlen(key);
    void *it = NULL;
    for (struct fy_node_pair *p; (p = fy_node_mapping_iterate(map, &it));) {
        struct fy_node *k = fy_node_pair_key(p);
        size_t len = 0;
        const char *s = k && fy_node_get_type(k) == FYNT_SCALAR ? fy_node_get_scalar(k, &len) : NULL;
        if (s && len == klen && memcmp(s, key, len) == 0)
            return p;
    }
    return NULL;
}

struct fy_node *trike_yaml_get(struct fy_node *map, const char *key, struct fy_node **key_node)
{
    if (key_node)
        *key_node = NULL;
    if (!map || fy_node_get_type(map) != FYNT_MAPPING)
        return NULL;
    struct fy_node_pair *p = pair_of(map, key);
    if (!p)
        return NULL;
    if (key_node)
        *key_node = fy_node_pair_key(p);
    return fy_node_pair_value(p);
}

int trike_yaml_check_keys(trike_yaml *y, struct fy_node *map, const char *const *allowed,
                          const char *what)
{
    if (!map || fy_node_get_type(map) != FYNT_MAPPING)
        return trike_yaml_fail(y, map, TRIKE_EMODEL, "%s must be a mapping of keys", what);
    void *it = NULL;
    struct fy_node_pair *p;
    while ((p = fy_node_mapping_iterate(map, &it))) {
        struct fy_node *k = fy_node_pair_key(p);
        size_t len = 0;
        const char *s = k ? fy_node_get_scalar(k, &len) : NULL;
        int ok = 0;
        for (int i = 0; s && allowed[i]; i++)
            if (strlen(allowed[i]) == len && memcmp(allowed[i], s, len) == 0)
                ok = 1;
        if (!ok) {
            char list[300] = "", word[64] = "";
            for (int i = 0; allowed[i]; i++) {
                strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
                strncat(list, allowed[i], sizeof list - strlen(list) - 1);
            }
            snprintf(word, sizeof word, "%.*s", s ? (int)(len > 60 ? 60 : len) : 1, s ? s : "?");
            const char *near = trike_closest(word, allowed, -1);
            char hint[96] = "";
            if (near)
                snprintf(hint, sizeof hint, ": did you mean '%s'?", near);
            /* a key a --set override added is reported as the override's */
            struct fy_node *at = override_of(y, fy_node_pair_value(p)) >= 0 ? fy_node_pair_value(p) : k;
            return trike_yaml_fail(y, at, TRIKE_EMODEL, "unknown key '%s' in %s%s (allowed: %s)", word, what, hint,
                                   list);
        }
    }
    return TRIKE_OK;
}

int trike_yaml_number(trike_yaml *y, struct fy_node *n, const char *what, double *out)
{
    if (!n || fy_node_get_type(n) != FYNT_SCALAR)
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "%s must be a number", what);
    size_t len = 0;
    const char *s = fy_node_get_scalar(n, &len);
    char buf[128];
    if (!s || len == 0 || len >= sizeof buf)
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "%s must be a number, got '%.*s'", what,
                               s ? (int)(len > 40 ? 40 : len) : 0, s ? s : "");
    memcpy(buf, s, len);
    buf[len] = '\0';
    const char *p = buf;
    while (*p == '+' || *p == '-')
        p++;
    if (*p == '.')
        p++;
    if (strncasecmp(p, "inf", 3) == 0 || strncasecmp(p, "nan", 3) == 0)
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "%s must be finite, got '%s'", what, buf);
    char *end = NULL;
    errno = 0;
    double v = strtod(buf, &end);
    while (end && isspace((unsigned char)*end))
        end++;
    if (!end || end == buf || *end != '\0')
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "%s must be a number, got '%s'", what, buf);
    /* overflow is an error; underflow (a subnormal, or below it to 0) is a number */
    if (!isfinite(v))
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "%s is out of the range of double: '%s'", what, buf);
    *out = v;
    return TRIKE_OK;
}

int trike_yaml_string(trike_yaml *y, struct fy_node *n, const char *what, char *buf, size_t size)
{
    if (!n || fy_node_get_type(n) != FYNT_SCALAR)
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "%s must be a string", what);
    size_t len = 0;
    const char *s = fy_node_get_scalar(n, &len);
    if (!s)
        s = "";
    if (len >= size)
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "%s is longer than %zu characters", what,
                               size - 1);
    memcpy(buf, s, len);
    buf[len] = '\0';
    return TRIKE_OK;
}

/* rows x cols of a list of rows, checking that it is one */
static int matrix_shape(trike_yaml *y, struct fy_node *n, const char *what, int *rows, int *cols)
{
    const trike_yaml_lift *lf = lifted(y, n);
    if (lf) {
        *rows = lf->rows;
        *cols = lf->cols;
        return TRIKE_OK;
    }
    if (!n || fy_node_get_type(n) != FYNT_SEQUENCE || fy_node_sequence_item_count(n) == 0)
        return trike_yaml_fail(y, n, TRIKE_EMODEL,
                               "%s must be a matrix written as a list of rows, e.g. [[1, 0], [0, 1]]",
                               what);
    int r = fy_node_sequence_item_count(n), c = -1;
    void *it = NULL; /* the iterator: get_by_index walks from the head (quadratic) */
    for (int i = 0; i < r; i++) {
        struct fy_node *row = fy_node_sequence_iterate(n, &it);
        if (fy_node_get_type(row) != FYNT_SEQUENCE)
            return trike_yaml_fail(y, row, TRIKE_EMODEL,
                                   "%s: row %d must be a list of numbers, e.g. [1, 0]", what, i + 1);
        int ci = fy_node_sequence_item_count(row);
        if (c < 0)
            c = ci;
        if (ci != c || ci == 0)
            return trike_yaml_fail(y, row, TRIKE_EMODEL,
                                   "%s: row %d has %d entries where row 1 has %d", what, i + 1, ci, c);
    }
    *rows = r;
    *cols = c;
    return TRIKE_OK;
}

int trike_yaml_matrix(trike_yaml *y, struct fy_node *n, const char *what, int rows, int cols,
                      trike_mat *out)
{
    int r, c, rc = matrix_shape(y, n, what, &r, &c);
    if (rc != TRIKE_OK)
        return rc;
    if ((rows >= 0 && r != rows) || (cols >= 0 && c != cols))
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "%s must be %dx%d, it is %dx%d", what,
                               rows >= 0 ? rows : r, cols >= 0 ? cols : c, r, c);
    trike_mat m;
    rc = trike_mat_alloc(&m, r, c);
    if (rc != TRIKE_OK)
        return trike_yaml_fail(y, n, rc, "out of memory reading %s", what);
    const trike_yaml_lift *lf = lifted(y, n);
    if (lf) { /* read from the text already: row-major into the column-major matrix, in tiles
                   of 32 x 32 (row by row, every store a new cache line: 4 % of a 2000-state read) */
        for (int i0 = 0; i0 < r; i0 += 32)
            for (int j0 = 0; j0 < c; j0 += 32) {
                const int i1 = i0 + 32 < r ? i0 + 32 : r, j1 = j0 + 32 < c ? j0 + 32 : c;
                for (int j = j0; j < j1; j++)
                    for (int i = i0; i < i1; i++)
                        TRIKE_MAT_AT(m, i, j) = lf->v[(size_t)i * (size_t)c + (size_t)j];
            }
        *out = m;
        return TRIKE_OK;
    }
    /* sequences walked with their iterators: one pass over the entries (get_by_index walks
       from the head, which made a 2000-state matrix O(n^3): 30 s) */
    void *rit = NULL;
    for (int i = 0; i < r && rc == TRIKE_OK; i++) {
        struct fy_node *row = fy_node_sequence_iterate(n, &rit);
        void *eit = NULL;
        for (int j = 0; j < c && rc == TRIKE_OK; j++) {
            struct fy_node *e = fy_node_sequence_iterate(row, &eit);
            double *dst = &TRIKE_MAT_AT(m, i, j);
            size_t len;
            const char *str = fy_node_get_type(e) == FYNT_SCALAR ? fy_node_get_scalar(e, &len) : NULL;
            char *end;
            char tmp[64];
            /* the common case, a plain number, without the message's formatting */
            if (str && len > 0 && len < sizeof tmp) {
                memcpy(tmp, str, len);
                tmp[len] = '\0';
                *dst = strtod(tmp, &end);
                if (*end == '\0' && isfinite(*dst) && !fy_node_is_alias(e))
                    continue;
            }
            char ew[96];
            snprintf(ew, sizeof ew, "%s[%d][%d]", what, i + 1, j + 1);
            rc = trike_yaml_number(y, e, ew, dst);
        }
    }
    if (rc != TRIKE_OK) {
        trike_mat_free(&m);
        return rc;
    }
    *out = m;
    return TRIKE_OK;
}

static int power_of(trike_yaml *y, struct fy_node *k, const char *what, int *p)
{
    double v;
    char w[96];
    snprintf(w, sizeof w, "%s: the power of speed", what);
    int rc = trike_yaml_number(y, k, w, &v);
    if (rc != TRIKE_OK)
        return rc;
    if (v != floor(v) || v < TRIKE_SPMAT_PMIN || v > TRIKE_SPMAT_PMAX)
        return trike_yaml_fail(y, k, TRIKE_EMODEL,
                               "%s: powers of speed must be integers from -2 to 2, got %g", what, v);
    *p = (int)v;
    return TRIKE_OK;
}

int trike_yaml_spmat_size(trike_yaml *y, struct fy_node *n, const char *what, int *rows, int *cols)
{
    if (n && fy_node_get_type(n) == FYNT_MAPPING) {
        struct fy_node_pair *p =
            fy_node_mapping_item_count(n) > 0 ? fy_node_mapping_get_by_index(n, 0) : NULL;
        if (!p)
            return trike_yaml_fail(y, n, TRIKE_EMODEL,
                                   "%s: a speed-dependent matrix needs at least one power", what);
        return matrix_shape(y, fy_node_pair_value(p), what, rows, cols);
    }
    return matrix_shape(y, n, what, rows, cols);
}

int trike_yaml_spmat(trike_yaml *y, struct fy_node *n, const char *what, int rows, int cols,
                     trike_spmat *out)
{
    int r, c, rc = trike_yaml_spmat_size(y, n, what, &r, &c);
    if (rc != TRIKE_OK)
        return rc;
    if (rows >= 0)
        r = rows;
    if (cols >= 0)
        c = cols;
    memset(out, 0, sizeof *out);
    out->rows = r;
    out->cols = c;
    if (fy_node_get_type(n) == FYNT_SEQUENCE || lifted(y, n))
        return trike_yaml_matrix(y, n, what, r, c, &out->term[0 - TRIKE_SPMAT_PMIN]);
    void *it = NULL;
    struct fy_node_pair *p;
    while ((p = fy_node_mapping_iterate(n, &it))) {
        int pw = 0;
        rc = power_of(y, fy_node_pair_key(p), what, &pw);
        if (rc == TRIKE_OK && out->term[pw - TRIKE_SPMAT_PMIN].data) /* 0 and 0.0, say: the first leaked */
            rc = trike_yaml_fail(y, fy_node_pair_key(p), TRIKE_EMODEL, "%s: the u^%d term is given twice", what, pw);
        if (rc == TRIKE_OK) {
            char w[96];
            snprintf(w, sizeof w, "%s (u^%d term)", what, pw);
            rc = trike_yaml_matrix(y, fy_node_pair_value(p), w, r, c,
                                   &out->term[pw - TRIKE_SPMAT_PMIN]);
        }
        if (rc != TRIKE_OK) {
            trike_spmat_free(out);
            return rc;
        }
    }
    return TRIKE_OK;
}

int trike_yaml_names(trike_yaml *y, struct fy_node *n, const char *what, int count,
                     trike_names *out)
{
    if (!n || fy_node_get_type(n) != FYNT_SEQUENCE)
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "%s must be a list of names", what);
    int k = fy_node_sequence_item_count(n);
    if (k != count)
        return trike_yaml_fail(y, n, TRIKE_EMODEL, "%s has %d names but the model has %d", what,
                               k, count);
    int rc = trike_names_alloc(out, count, "");
    if (rc != TRIKE_OK)
        return trike_yaml_fail(y, n, rc, "out of memory");
    for (int i = 0; i < count && rc == TRIKE_OK; i++) {
        struct fy_node *e = fy_node_sequence_get_by_index(n, i);
        char buf[64];
        char w[96];
        snprintf(w, sizeof w, "%s[%d]", what, i + 1);
        rc = trike_yaml_string(y, e, w, buf, sizeof buf);
        if (rc == TRIKE_OK && buf[0] == '\0')
            rc = trike_yaml_fail(y, e, TRIKE_EMODEL, "%s is empty", w);
        if (rc == TRIKE_OK) {
            for (const char *c = buf; *c && rc == TRIKE_OK; c++)
                if (isspace((unsigned char)*c) || *c == ',' || *c == '=')
                    rc = trike_yaml_fail(y, e, TRIKE_EMODEL,
                                         "%s '%s': names may not contain spaces, ',' or '='", w, buf);
        }
        if (rc == TRIKE_OK && trike_names_find(out, buf) >= 0)
            rc = trike_yaml_fail(y, e, TRIKE_EMODEL, "%s: the name '%s' is used twice", what, buf);
        if (rc == TRIKE_OK)
            rc = trike_names_set(out, i, buf);
    }
    if (rc != TRIKE_OK)
        trike_names_free(out);
    return rc;
}

/* ---- overrides -------------------------------------------------------------------------- */

/* the element of a sequence named by comp: a 1-based index or the value of its name: key */
static struct fy_node *seq_element(struct fy_node *seq, const char *comp)
{
    char *end;
    long idx = strtol(comp, &end, 10);
    int count = fy_node_sequence_item_count(seq);
    if (*comp && *end == '\0')
        return idx >= 1 && idx <= count ? fy_node_sequence_get_by_index(seq, (int)idx - 1) : NULL;
    for (int i = 0; i < count; i++) {
        struct fy_node *e = fy_node_sequence_get_by_index(seq, i);
        struct fy_node *nm = trike_yaml_get(e, "name", NULL);
        size_t len;
        const char *s = nm && fy_node_get_type(nm) == FYNT_SCALAR ? fy_node_get_scalar(nm, &len) : NULL;
        if (s && strlen(comp) == len && memcmp(s, comp, len) == 0)
            return e;
    }
    return NULL;
}

struct fy_node *trike_yaml_lookup(trike_yaml *y, const char *key)
{
    char path[256];
    if (!key || !key[0] || strlen(key) >= sizeof path)
        return NULL;
    snprintf(path, sizeof path, "%s", key);
    struct fy_node *cur = y->root;
    char *save = NULL;
    for (char *comp = strtok_r(path, ".", &save); comp && cur; comp = strtok_r(NULL, ".", &save)) {
        enum fy_node_type t = fy_node_get_type(cur);
        cur = t == FYNT_MAPPING ? trike_yaml_get(cur, comp, NULL) : t == FYNT_SEQUENCE ? seq_element(cur, comp) : NULL;
    }
    return cur;
}

static int ov_fail(trike_yaml *y, const trike_override *o, const char *msg, const char *comp)
{
    if (y->diag) {
        char where[256], m[400];
        snprintf(where, sizeof where, "--set %s=%s", o->key, o->value);
        snprintf(m, sizeof m, msg, comp);
        diag_set(y->diag, where, 0, 0, m);
    }
    return TRIKE_EMODEL;
}

/* VALUE as a node of doc. libfyaml 0.7.12's fy_node_build_from_string reads freed memory
 * when its text does not parse ("," or "]": a crash under AddressSanitizer, found by
 * tests/fuzz/fuzz_set), so the value is parsed as a document of its own and copied. */
static struct fy_node *build_value(struct fy_document *doc, const char *text)
{
    struct fy_parse_cfg pc;
    memset(&pc, 0, sizeof pc);
    pc.flags = FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2;
    struct diag_capture cap = {0}; /* libfyaml's words are not used: the caller says what failed */
    struct fy_diag_cfg dc;
    fy_diag_cfg_default(&dc);
    dc.fp = NULL;
    dc.output_fn = capture_diag;
    dc.user = &cap;
    struct fy_diag *fyd = fy_diag_create(&dc);
    if (!fyd)
        return NULL;
    pc.diag = fyd;
    struct fy_document *vd = fy_document_build_from_string(&pc, text, strlen(text));
    struct fy_node *root = vd ? fy_document_root(vd) : NULL, *copy = root ? fy_node_copy(doc, root) : NULL;
    fy_document_destroy(vd);
    fy_diag_unref(fyd);
    return copy;
}

int trike_yaml_apply_overrides(trike_yaml *y, const trike_override *ov, size_t nov)
{
    if (nov > TRIKE_YAML_MAX_OVERRIDES) {
        if (y->diag)
            diag_set(y->diag, "--set", 0, 0, "too many --set overrides (at most 64)");
        return TRIKE_EINVAL;
    }
    y->ov = ov;
    y->nov = 0;
    /* an override into a lifted matrix (M.1.2) needs its nodes: the text is parsed again as it is */
    for (size_t k = 0; y->nlift && k < nov; k++) {
        char path[256];
        if (!ov[k].key || strlen(ov[k].key) >= sizeof path)
            continue;
        snprintf(path, sizeof path, "%s", ov[k].key);
        struct fy_node *cur = y->root;
        char *save = NULL;
        for (char *comp = strtok_r(path, ".", &save); comp && cur; comp = strtok_r(NULL, ".", &save)) {
            if (lifted(y, cur)) {
                fy_document_destroy(y->doc);
                y->doc = NULL;
                y->root = NULL;
                unlift(y);
                int rc = parse(y, y->text, y->len);
                if (rc != TRIKE_OK)
                    return rc;
                break;
            }
            enum fy_node_type t = fy_node_get_type(cur);
            cur = t == FYNT_MAPPING ? trike_yaml_get(cur, comp, NULL) : t == FYNT_SEQUENCE ? seq_element(cur, comp) : NULL;
        }
    }
    for (size_t k = 0; k < nov; k++) {
        const trike_override *o = &ov[k];
        char path[256];
        if (!o->key || !o->value || !o->key[0] || strlen(o->key) >= sizeof path)
            return ov_fail(y, o, "an override is KEY=VALUE with a non-empty KEY%s", "");
        snprintf(path, sizeof path, "%s", o->key);
        /* every component named: "." or "a..b" would walk nowhere and be ignored */
        if (path[0] == '.' || path[strlen(path) - 1] == '.' || strstr(path, ".."))
            return ov_fail(y, o, "the key has an empty component (KEY is a.b.c)%s", "");
        int line, col;
        const char *why;
        if (check_text(o->value, strlen(o->value), &line, &col, &why) ||
            check_text(o->key, strlen(o->key), &line, &col, &why))
            return ov_fail(y, o, "%s", why);
        struct fy_node *val = build_value(y->doc, o->value);
        if (!val || !o->value[0]) {
            if (val)
                fy_node_free(val);
            return ov_fail(y, o, "the value is not valid YAML%s", "");
        }
        struct fy_node *cur = y->root;
        char *save = NULL;
        char *comp = strtok_r(path, ".", &save);
        while (comp) {
            char *next = strtok_r(NULL, ".", &save);
            enum fy_node_type t = fy_node_get_type(cur);
            if (t == FYNT_MAPPING) {
                struct fy_node_pair *p = pair_of(cur, comp);
                if (!next) {
                    int bad = 0;
                    if (p) {
                        bad = fy_node_pair_set_value(p, val) != 0;
                    } else { /* a key the file does not give (checked against the allowed ones later) */
                        struct fy_node *kn = fy_node_create_scalar_copy(y->doc, comp, FY_NT);
                        bad = !kn || fy_node_mapping_append(cur, kn, val) != 0;
                        if (bad && kn) /* libfyaml refused it (found by fuzz_set: the node leaked) */
                            fy_node_free(kn);
                    }
                    if (bad) {
                        fy_node_free(val);
                        return ov_fail(y, o, "the key '%s' cannot be set here", comp);
                    }
                    break;
                }
                if (!p) {
                    fy_node_free(val);
                    return ov_fail(y, o, "the model has no key '%s' on this path", comp);
                }
                cur = fy_node_pair_value(p);
            } else if (t == FYNT_SEQUENCE) {
                struct fy_node *e = seq_element(cur, comp);
                if (!e) {
                    fy_node_free(val);
                    return ov_fail(y, o, "no list element '%s' (use a 1-based index or a name)", comp);
                }
                if (!next) {
                    if (fy_node_sequence_insert_before(cur, e, val) != 0) {
                        fy_node_free(val);
                        return ov_fail(y, o, "list element '%s' cannot be set", comp);
                    }
                    fy_node_free(fy_node_sequence_remove(cur, e));
                    break;
                }
                cur = e;
            } else {
                fy_node_free(val);
                return ov_fail(y, o, "'%s' is inside a plain value, which has no keys", comp);
            }
            comp = next;
        }
        y->ov_node[y->nov++] = val;
    }
    return TRIKE_OK;
}
