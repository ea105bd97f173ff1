/* Large numeric matrices read straight from the text (io/yaml_lift.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "io/yaml_lift.h"
#include "linalg/bigmem.h"
#include "trike/status.h"

static int blank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
static int num_char(char c) { return (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E'; }

/* blanks, line breaks and comments ('#' after a blank or at a line's start, to the line's end) */
static size_t skip(const char *t, size_t len, size_t i)
{
    for (;;) {
        while (i < len && blank(t[i]))
            i++;
        if (i < len && t[i] == '#' && i > 0 && blank(t[i - 1])) {
            while (i < len && t[i] != '\n')
                i++;
            continue;
        }
        return i;
    }
}

/* Clinger's fast path (W. D. Clinger, "How to read floating point numbers accurately", PLDI
   1990): a decimal w 10^q with the integer w < 2^53 and |q| <= 22 is w * 10^q or w / 10^-q
   correctly rounded, one IEEE operation on two exact doubles. The token [s, e) in the plain
   form [-+]digits[.digits][(e|E)[-+]digits]; 0 when it is not, or is beyond the fast path
   (then strtod reads it) */
static int fast_decimal(const char *t, size_t s, size_t e, double *x)
{
    static const double p10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                   1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    size_t i = s;
    const int neg = t[i] == '-';
    if (t[i] == '-' || t[i] == '+')
        i++;
    unsigned long long w = 0;
    int q = 0, nd = 0, any = 0;
    for (; i < e && t[i] >= '0' && t[i] <= '9'; i++, any = 1) {
        if (w >= (1ULL << 53) / 10)
            return 0;
        w = 10 * w + (unsigned)(t[i] - '0');
        nd += w != 0;
    }
    if (i < e && t[i] == '.')
        for (i++; i < e && t[i] >= '0' && t[i] <= '9'; i++, any = 1) {
            if (w >= (1ULL << 53) / 10)
                return 0;
            w = 10 * w + (unsigned)(t[i] - '0');
            q--;
        }
    if (!any)
        return 0;
    if (i < e && (t[i] == 'e' || t[i] == 'E')) {
        int eneg = 0, ex = 0, dig = 0;
        i++;
        if (i < e && (t[i] == '-' || t[i] == '+'))
            eneg = t[i++] == '-';
        for (; i < e && t[i] >= '0' && t[i] <= '9'; i++, dig = 1)
            if ((ex = 10 * ex + (t[i] - '0')) > 400)
                return 0;
        if (!dig)
            return 0;
        q += eneg ? -ex : ex;
    }
    if (i != e || q < -22 || q > 22)
        return 0;
    (void)nd;
    const double v = q >= 0 ? (double)w * p10[q] : (double)w / p10[-q];
    *x = neg ? -v : v;
    return 1;
}

/* one number token at t[i] read whole (the fast path, else strtod), finite: its end, or 0 */
static size_t number_at(const char *t, size_t len, size_t i, double *x)
{
    const size_t s = i;
    while (i < len && num_char(t[i]))
        i++;
    char buf[64], *e;
    if (i == s || i - s >= sizeof buf) /* a longer token is the node reader's (it caps them) */
        return 0;
    if (fast_decimal(t, s, i, x))
        return isfinite(*x) ? i : 0;
    if (i == s || i - s >= sizeof buf)
        return 0;
    memcpy(buf, t + s, i - s);
    buf[i - s] = '\0';
    *x = strtod(buf, &e);
    return *e || !isfinite(*x) ? 0 : i;
}

/* the entries: counted in a first pass over the matrix (count: only the tokens' form is
   looked at), then converted, each once, into an array of exactly their number (a grown one
   cost 3 times the entries at its last doubling: 65 bytes an entry, tests/test_stream.c) */
typedef struct dbuf {
    double *v;
    size_t n, cap;
    int count;
} dbuf;

static int push(dbuf *b, double x)
{
    if (!b->count) {
        if (b->n == b->cap)
            return 0;
        b->v[b->n] = x;
    }
    b->n++;
    return 1;
}

/* a number token at t[i]: its end, or 0; converted into *x unless b only counts */
static size_t token_at(const char *t, size_t len, size_t i, double *x, const dbuf *b)
{
    if (!b->count)
        return number_at(t, len, i, x);
    const size_t s = i;
    while (i < len && num_char(t[i]))
        i++;
    *x = 0.0;
    return i > s && i - s < 64 ? i : 0;
}

/* the matrix whose '[' is t[p]: its end (past the last ']'), or 0 when it is not one of rows
   of finite numbers of one length; the entries into v (row-major) */
static size_t matrix_at(const char *t, size_t len, size_t p, trike_yaml_lift *m, dbuf *v)
{
    v->n = 0;
    size_t i = skip(t, len, p + 1), k = 0;
    int r = 0, c = -1;
    for (;;) {
        if (i >= len || t[i] != '[')
            return 0;
        i++;
        int ci = 0;
        for (;;) {
            i = skip(t, len, i);
            const size_t s = i;
            double x;
            if (!(i = token_at(t, len, i, &x, v)))
                return 0;
            if (k == 0)
                m->first = s;
            if (!push(v, x))
                return 0;
            k++;
            ci++;
            i = skip(t, len, i);
            if (i < len && t[i] == ',') { /* a trailing comma ("[1, 2, ]") is YAML's too */
                i = skip(t, len, i + 1);
                if (i < len && t[i] == ']') {
                    i++;
                    break;
                }
                continue;
            }
            if (i < len && t[i] == ']') {
                i++;
                break;
            }
            return 0;
        }
        if (c >= 0 && ci != c)
            return 0;
        c = ci;
        r++;
        i = skip(t, len, i);
        if (i < len && t[i] == ',') {
            i = skip(t, len, i + 1);
            if (i < len && t[i] == ']')
                break;
            continue;
        }
        if (i < len && t[i] == ']')
            break;
        return 0;
    }
    m->rows = r;
    m->cols = c;
    return i + 1;
}

/* the column of t[i] (bytes from its line's start) */
static size_t column_of(const char *t, size_t i)
{
    size_t c = 0;
    while (i > c && t[i - c - 1] != '\n')
        c++;
    return c;
}

/* past blanks and tabs on a line */
static size_t skip_line(const char *t, size_t len, size_t i)
{
    while (i < len && (t[i] == ' ' || t[i] == '\t'))
        i++;
    return i;
}

/* the line's rest from i holds nothing but blanks or a comment */
static int line_rest_empty(const char *t, size_t len, size_t i)
{
    i = skip_line(t, len, i);
    return i >= len || t[i] == '\n' || t[i] == '\r' || (t[i] == '#' && blank(t[i - 1]));
}

/* the next line's content after the line that holds t[i]: its position (len at the text's end),
   skipping lines that are blank or comments; -1 in *col when a tab indents it */
static size_t next_content(const char *t, size_t len, size_t i, long *col)
{
    for (;;) {
        while (i < len && t[i] != '\n')
            i++;
        if (i >= len)
            return len;
        size_t j = ++i;
        while (j < len && t[j] == ' ')
            j++;
        if (j < len && t[j] == '\t') {
            *col = -1;
            return j;
        }
        if (j >= len || t[j] == '\n' || t[j] == '\r' || t[j] == '#')
            continue;
        *col = (long)(j - i);
        return j;
    }
}

/* a "- " item at t[i] of a block sequence */
static int dash(const char *t, size_t len, size_t i) { return i + 1 < len && t[i] == '-' && blank(t[i + 1]); }

/* a line break in t[a, b): the blanks between a row's tokens, a byte or two (memchr's call
   was 8 % of a 2000-state read) */
static int has_break(const char *t, size_t a, size_t b)
{
    for (; a < b; a++)
        if (t[a] == '\n')
            return 1;
    return 0;
}

/* one row of a block matrix after its "- ": a flow row [a, b, ...] or a block sequence of
   numbers ("- a" lines at one column); the entries into v at k (when v), their count in *n;
   the end of its last token, or 0 */
static size_t block_row(const char *t, size_t len, size_t i, dbuf *v, size_t k, int *n, trike_yaml_lift *m)
{
    *n = 0;
    if (t[i] == '[') {
        for (i++;;) {
            const size_t from = i;
            i = skip(t, len, i);
            if (has_break(t, from, i)) /* a row over lines: its indentation is libfyaml's to judge */
                return 0;
            const size_t s = i;
            double x;
            if (!(i = token_at(t, len, i, &x, v)))
                return 0;
            if (k + (size_t)*n == 0)
                m->first = s;
            if (!push(v, x))
                return 0;
            ++*n;
            const size_t from2 = i;
            i = skip(t, len, i);
            if (i < len && t[i] == ',') {
                const size_t from3 = i + 1;
                i = skip(t, len, i + 1);
                if (has_break(t, from2, i) || has_break(t, from3, i))
                    return 0;
                if (i < len && t[i] == ']')
                    return i + 1;
                continue;
            }
            if (has_break(t, from2, i))
                return 0;
            return i < len && t[i] == ']' ? i + 1 : 0;
        }
    }
    if (!dash(t, len, i))
        return 0;
    const long col = (long)column_of(t, i);
    for (;;) { /* "- x" items at col */
        size_t s = skip_line(t, len, i + 1);
        double x;
        const size_t e = token_at(t, len, s, &x, v);
        if (!e || !line_rest_empty(t, len, e))
            return 0;
        if (k + (size_t)*n == 0)
            m->first = s;
        if (!push(v, x))
            return 0;
        ++*n;
        long c = 0;
        const size_t nx = next_content(t, len, e, &c);
        if (nx >= len || c != col || !dash(t, len, nx))
            return e;
        i = nx;
    }
}

/* the block sequence of rows whose first "- " is t[p] (at column d, below or at the key's
   indentation ind): its end (past the last row's last token), or 0 when it is not rows of
   finite numbers of one length; the entries into v (row-major) */
static size_t block_at(const char *t, size_t len, size_t p, long ind, trike_yaml_lift *m, dbuf *v)
{
    v->n = 0;
    const long d = (long)column_of(t, p);
    if (d < ind)
        return 0;
    size_t i = p, k = 0, end = 0;
    int r = 0, c = -1;
    for (;;) {
        const size_t s = skip_line(t, len, i + 1);
        int n;
        if (memchr(t + i + 1, '\t', s - i - 1)) /* a tab after the dash: libfyaml's rules for it */
            return 0;
        if (s >= len || !(end = block_row(t, len, s, v, k, &n, m)) || !line_rest_empty(t, len, end))
            return 0;
        if ((c >= 0 && n != c) || n < 1)
            return 0;
        c = n;
        k += (size_t)n;
        r++;
        long col = 0;
        const size_t nx = next_content(t, len, end, &col);
        if (col < 0)
            return 0;
        if (nx < len && col == d && dash(t, len, nx)) {
            i = nx;
            continue;
        }
        if (nx < len && col > d)
            return 0; /* more of something at a deeper indentation: not a plain matrix */
        break;
    }
    m->rows = r;
    m->cols = c;
    return end;
}

void trike_yaml_lift_free(trike_yaml_lift *lifts, size_t n)
{
    for (size_t i = 0; lifts && i < n; i++)
        free(lifts[i].v);
    free(lifts);
}

/* a node starts after these (a quote, a block scalar's | or >, a flow collection) */
static int node_start(char prev, size_t prev_pos, size_t i, const char *t)
{
    if (prev == 0 || prev == ',' || prev == '[' || prev == '{')
        return 1;
    /* after a quoted key, ':' is an indicator with or without a blank ("name":'x', JSON-like) */
    if (prev == ':' && prev_pos > 0 && (t[prev_pos - 1] == '"' || t[prev_pos - 1] == '\''))
        return 1;
    /* ':', '-' and '?' are indicators only before a blank ("a:b", "-1", "?x" are scalars) */
    return (prev == ':' || prev == '-' || prev == '?') && prev_pos + 1 < i && blank(t[prev_pos + 1]);
}

static int key_char(char c) { return num_char(c) || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }

/* the start of the line that holds t[i] */
static size_t line_start(const char *t, size_t i)
{
    while (i > 0 && t[i - 1] != '\n')
        i--;
    return i;
}

/* the spaces that indent the line starting at ls; -1 when a tab comes before its content */
static long indent_of(const char *t, size_t len, size_t ls)
{
    size_t k = ls;
    while (k < len && t[k] == ' ')
        k++;
    return k < len && t[k] == '\t' ? -1 : (long)(k - ls);
}

typedef struct key {
    int ok;       /* a key of plain characters at a line's start or after '{' or ',' */
    int top;      /* at column 0: a key of the model's top-level mapping */
    int matrix;   /* one of the matrices of a state_space or second_order model */
    int power;    /* an integer power of speed, -2 to 2 */
    long indent;  /* its line's indentation */
} key;

/* the key that the ':' at t[c] ends, on the line that starts at ls (the scanner knows it:
   walking back to it for every key made a long line of many keys quadratic, 640 KB 7.6 s:
   issue 29 item 16) */
static key key_at(const char *t, size_t len, size_t c, size_t ls)
{
    key k = {0};
    size_t i = c;
    while (i > 0 && key_char(t[i - 1]))
        i--;
    if (i == c || c - i > 15)
        return k;
    size_t j = i;
    while (j > 0 && (t[j - 1] == ' ' || t[j - 1] == '\t'))
        j--;
    if (!(j == 0 || t[j - 1] == '\n' || t[j - 1] == '{' || t[j - 1] == ','))
        return k;
    k.ok = 1;
    k.indent = indent_of(t, len, ls);
    k.top = i == ls;
    char name[16], *e;
    memcpy(name, t + i, c - i);
    name[c - i] = '\0';
    k.matrix = c - i == 1 && strchr("ABCDEFKM", name[0]);
    const double p = strtod(name, &e);
    k.power = *e == '\0' && p == floor(p) && p >= -2 && p <= 2;
    return k;
}

/* every line of the matrix t[at, end) that does not hold its '[' is indented by spaces more
   than the key's line (indent), and so is the '[' line when the matrix starts below its key:
   what libfyaml asks of a flow collection's lines, so that the string that replaces the
   matrix is refused, or not, as the matrix would be */
static int indented(const char *t, size_t len, size_t at, size_t end, size_t key_pos, long indent)
{
    if (indent < 0)
        return 0;
    const size_t first = line_start(t, at);
    if (first > key_pos) {
        const long d = indent_of(t, len, first);
        if (d <= indent)
            return 0;
    }
    for (size_t k = at; k < end; k++) {
        if (t[k] != '\n')
            continue;
        const long d = indent_of(t, len, k + 1);
        size_t c = k + 1 + (d > 0 ? (size_t)d : 0);
        const int content = c < end && t[c] != '\n' && t[c] != '\r';
        if (d < 0 || (content && d <= indent))
            return 0;
    }
    return 1;
}

/* the second pass of a matrix counted in vals: its entries converted into an array of their
   number. 1 done, 0 when a token is no finite number after all (the matrix is left to
   libfyaml), -1 out of memory (vals.count set to -1) */
static int filled(const char *t, size_t len, size_t i, long ind, int block, trike_yaml_lift *m, dbuf *vals)
{
    const size_t n = vals->n;
    vals->v = trike_big_alloc((n ? n : 1) * sizeof *vals->v);
    if (!vals->v) {
        vals->count = -1;
        return -1;
    }
    vals->count = 0;
    vals->cap = n;
    const size_t end = block ? block_at(t, len, i, ind, m, vals) : matrix_at(t, len, i, m, vals);
    if (end && vals->n == n)
        return 1;
    free(vals->v);
    *vals = (dbuf){0};
    return 0;
}

/* room for one more lift, and the modified copy of the text made at the first (the caller's
   text need not end in a NUL) */
static int room(const char *t, size_t len, char **mod, trike_yaml_lift **lifts, size_t n, size_t *cap)
{
    if (!*mod) {
        if (!(*mod = trike_big_alloc(len + 1)))
            return TRIKE_ENOMEM;
        memcpy(*mod, t, len);
        (*mod)[len] = '\0';
    }
    if (n == *cap) {
        const size_t nc = *cap ? 2 * *cap : 8;
        trike_yaml_lift *l = realloc(*lifts, nc * sizeof *l);
        if (!l)
            return TRIKE_ENOMEM;
        *lifts = l;
        *cap = nc;
    }
    return TRIKE_OK;
}

int trike_yaml_lift_scan(const char *t, size_t len, char **mod, trike_yaml_lift **lifts, size_t *n)
{
    *mod = NULL;
    *lifts = NULL;
    *n = 0;
    /* a lone CR ends a line for libfyaml, not for this scanner: such a text is read the old way */
    for (const char *c = memchr(t, '\r', len); c; c = memchr(c + 1, '\r', len - (size_t)(c + 1 - t)))
        if ((size_t)(c + 1 - t) >= len || c[1] != '\n')
            return TRIKE_OK;
    size_t cap = 0;
    char prev = 0; /* the last non-blank character outside comments and quotes, 0 at a line's start */
    size_t prev_pos = 0;
    key k = {0};           /* the key of the last ':' */
    size_t key_pos = 0;    /* where that ':' is */
    int top_matrix = 0;    /* the last top-level key names a matrix (its powers are matrices) */
    size_t ls = 0;         /* the start of the line the scan is on */
    dbuf vals = {0};       /* the candidate matrix's entries */
    for (size_t i = 0; i < len; i++) {
        const char ch = t[i];
        if (ch == '\n') {
            ls = i + 1;
            prev = prev == ':' || prev == '-' || prev == ',' || prev == '[' || prev == '{' ? prev : 0;
            prev_pos = i;
            continue;
        }
        if (blank(ch))
            continue;
        if (i == 0 || t[i - 1] == '\n')
            top_matrix = 0; /* a new top-level entry (or a comment) */
        if (ch == '#' && (i == 0 || blank(t[i - 1]))) {
            while (i + 1 < len && t[i + 1] != '\n')
                i++;
            continue;
        }
        const int start = node_start(prev, prev_pos, i, t);
        if (start && (ch == '&' || ch == '!')) { /* an anchor or a tag: the node starts after it */
            while (i + 1 < len && !blank(t[i + 1]))
                i++;
            continue;
        }
        if (start && (ch == '\'' || ch == '"')) {
            for (i++; i < len; i++) {
                if (t[i] == '\n')
                    ls = i + 1; /* a quoted scalar over lines */
                if (ch == '"' && t[i] == '\\') { /* an escape: the next character is skipped */
                    if (++i < len && t[i] == '\n')
                        ls = i + 1; /* an escaped line break */
                } else if (t[i] == ch && !(ch == '\'' && i + 1 < len && t[i + 1] == '\'' && (i++, 1))) {
                    break;
                }
            }
            prev = ch;
            prev_pos = i;
            continue;
        }
        if (start && (ch == '|' || ch == '>') && prev != ',' && prev != '[' && prev != '{') {
            trike_yaml_lift_free(*lifts, *n); /* a block scalar: its lines are not followed */
            free(vals.v);
            free(*mod);
            *mod = NULL;
            *lifts = NULL;
            *n = 0;
            return TRIKE_OK;
        }
        if (ch == ':' && i + 1 < len && blank(t[i + 1])) {
            k = key_at(t, len, i, ls);
            key_pos = i;
            if (k.ok && k.top)
                top_matrix = k.matrix;
        }
        trike_yaml_lift m = {0};
        size_t end;
        /* a block sequence of rows below a matrix's key ("A:" then "- [1, 2]" or "- - 1" lines):
           its first "- " stays, the row after it becomes "" and every other byte of the rows a
           blank, so the node is a one-item sequence whose item the reader recognises */
        vals.count = 1;
        if (ch == '-' && prev == ':' && k.ok && ((k.top && k.matrix) || (!k.top && top_matrix && k.power)) &&
            key_pos < ls && skip_line(t, len, ls) == i && (end = block_at(t, len, i, k.indent, &m, &vals)) != 0 &&
            end - i >= TRIKE_YAML_LIFT_MIN && filled(t, len, i, k.indent, 1, &m, &vals) == 1) {
            if (room(t, len, mod, lifts, *n, &cap) != TRIKE_OK)
                goto nomem;
            const size_t q = skip_line(t, len, i + 1); /* the first row's start */
            /* one quoted string over the rows: their lines keep their line breaks and become
               blanks, so it is a valid multi-line scalar (every line after the first is blank
               but the last, whose quote is far right), which libfyaml reads faster than lines
               of blanks; rows at the key's own column were "" and then 2000 lines of 26 KB
               blanks, 0.5 s of libfyaml's time (a differential run of 1200 random files against
               libfyaml's own reading found no difference) */
            m.at = q;
            m.end = end;
            m.block = 1;
            m.v = vals.v; /* the entries, converted once, exactly their number */
            vals = (dbuf){0};
            (*lifts)[(*n)++] = m;
            for (size_t b = q; b < end; b++)
                if ((*mod)[b] != '\n' && (*mod)[b] != '\r')
                    (*mod)[b] = ' ';
            (*mod)[q] = '"';
            (*mod)[end - 1] = '"';
            /* the scan goes on after the matrix: its last line's comment, if any, is the text's */
            i = end - 1;
            prev = '"';
            prev_pos = i;
            continue;
        }
        if (ch == '[' && prev == ':' && start && k.ok && ((k.top && k.matrix) || (!k.top && top_matrix && k.power)) &&
            (end = matrix_at(t, len, i, &m, &vals)) != 0 && end - i >= TRIKE_YAML_LIFT_MIN &&
            indented(t, len, i, end, key_pos, k.indent) && filled(t, len, i, 0, 0, &m, &vals) == 1) {
            if (room(t, len, mod, lifts, *n, &cap) != TRIKE_OK)
                goto nomem;
            m.at = i;
            m.end = end;
            m.v = vals.v; /* the entries, converted once, exactly their number */
            vals = (dbuf){0};
            (*lifts)[(*n)++] = m;
            /* the same bytes as a quoted string, line breaks kept, so that lines and columns stay
               (an empty string followed by the blanks, tried, made libfyaml quadratic in a long
               line's trailing blanks) */
            for (size_t k = i; k < end; k++)
                if ((*mod)[k] != '\n' && (*mod)[k] != '\r')
                    (*mod)[k] = ' ';
            (*mod)[i] = (*mod)[end - 1] = '"';
            i = end - 1;
            prev = '"';
            prev_pos = i;
            continue;
        }
        if (vals.count < 0)
            goto nomem;
        prev = ch;
        prev_pos = i;
    }
    free(vals.v);
    return TRIKE_OK;
nomem:
    free(vals.v);
    trike_yaml_lift_free(*lifts, *n);
    free(*mod);
    *mod = NULL;
    *lifts = NULL;
    *n = 0;
    return TRIKE_ENOMEM;
}
