/* Large numeric matrices read straight from the text (io/yaml_lift.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "io/yaml_lift.h"
#include "trike/status.h"

static int blank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
static int num_char(char c) { return (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E'; }

static size_t skip(const char *t, size_t len, size_t i)
{
    while (i < len && blank(t[i]))
        i++;
    return i;
}

/* the matrix whose '[' is t[p]: its end (past the last ']'), or 0 when it is not one of rows
   of finite numbers of one length; the entries into v (row-major) when v is not NULL */
static size_t matrix_at(const char *t, size_t len, size_t p, trike_yaml_lift *m, double *v)
{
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
            while (i < len && num_char(t[i]))
                i++;
            char buf[64], *e;
            if (i == s || i - s >= sizeof buf)
                return 0;
            memcpy(buf, t + s, i - s);
            buf[i - s] = '\0';
            const double x = strtod(buf, &e);
            if (*e || !isfinite(x))
                return 0;
            if (k == 0)
                m->first = s;
            if (v)
                v[k] = x;
            k++;
            ci++;
            i = skip(t, len, i);
            if (i < len && t[i] == ',') {
                i++;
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

int trike_yaml_lift_scan(const char *t, size_t len, char **mod, trike_yaml_lift **lifts, size_t *n)
{
    *mod = NULL;
    *lifts = NULL;
    *n = 0;
    size_t cap = 0;
    char prev = 0; /* the last non-blank character outside comments and quotes, 0 at a line's start */
    size_t prev_pos = 0;
    key k = {0};           /* the key of the last ':' */
    size_t key_pos = 0;    /* where that ':' is */
    int top_matrix = 0;    /* the last top-level key names a matrix (its powers are matrices) */
    size_t ls = 0;         /* the start of the line the scan is on */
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
        if (ch == '[' && prev == ':' && start && k.ok && ((k.top && k.matrix) || (!k.top && top_matrix && k.power)) &&
            (end = matrix_at(t, len, i, &m, NULL)) != 0 && end - i >= TRIKE_YAML_LIFT_MIN &&
            indented(t, len, i, end, key_pos, k.indent)) {
            if (!*mod && !(*mod = malloc(len + 1)))
                goto nomem;
            if (*n == cap) {
                size_t nc = cap ? 2 * cap : 8;
                trike_yaml_lift *l = realloc(*lifts, nc * sizeof *l);
                if (!l)
                    goto nomem;
                *lifts = l;
                cap = nc;
            }
            if (*n == 0) { /* the caller's text need not end in a NUL */
                memcpy(*mod, t, len);
                (*mod)[len] = '\0';
            }
            m.at = i;
            m.end = end;
            m.v = malloc((size_t)m.rows * (size_t)m.cols * sizeof *m.v);
            if (!m.v)
                goto nomem;
            matrix_at(t, len, i, &m, m.v);
            (*lifts)[(*n)++] = m;
            /* the same bytes as a quoted string: line breaks kept, so lines and columns stay */
            for (size_t k = i; k < end; k++)
                if ((*mod)[k] != '\n' && (*mod)[k] != '\r')
                    (*mod)[k] = ' ';
            (*mod)[i] = (*mod)[end - 1] = '"';
            i = end - 1;
            prev = '"';
            prev_pos = i;
            continue;
        }
        prev = ch;
        prev_pos = i;
    }
    return TRIKE_OK;
nomem:
    trike_yaml_lift_free(*lifts, *n);
    free(*mod);
    *mod = NULL;
    *lifts = NULL;
    *n = 0;
    return TRIKE_ENOMEM;
}
