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
    if (prev == 0 || prev == ',' || prev == '[' || prev == '{' || prev == '?')
        return 1;
    return (prev == ':' || prev == '-') && prev_pos + 1 < i && blank(t[prev_pos + 1]);
}

/* the ':' at t[c] ends a key of plain characters that starts a line (after its indentation)
   or follows '{' or ',' (a flow mapping's key: {0: [[...]], 1: [[...]]}) */
static int simple_key(const char *t, size_t c)
{
    size_t i = c;
    while (i > 0 && (num_char(t[i - 1]) || (t[i - 1] >= 'A' && t[i - 1] <= 'Z') || (t[i - 1] >= 'a' && t[i - 1] <= 'z') ||
                     t[i - 1] == '_'))
        i--;
    if (i == c)
        return 0;
    while (i > 0 && (t[i - 1] == ' ' || t[i - 1] == '\t'))
        i--;
    return i == 0 || t[i - 1] == '\n' || t[i - 1] == '{' || t[i - 1] == ',';
}

int trike_yaml_lift_scan(const char *t, size_t len, char **mod, trike_yaml_lift **lifts, size_t *n)
{
    *mod = NULL;
    *lifts = NULL;
    *n = 0;
    size_t cap = 0;
    char prev = 0; /* the last non-blank character outside comments and quotes, 0 at a line's start */
    size_t prev_pos = 0;
    int key_ok = 0; /* the last ':' ends a simple key at a line's start or in a flow mapping */
    for (size_t i = 0; i < len; i++) {
        const char ch = t[i];
        if (ch == '\n') {
            prev = prev == ':' || prev == '-' || prev == ',' || prev == '[' || prev == '{' ? prev : 0;
            prev_pos = i;
            continue;
        }
        if (blank(ch))
            continue;
        if (ch == '#' && (i == 0 || blank(t[i - 1]))) {
            while (i + 1 < len && t[i + 1] != '\n')
                i++;
            continue;
        }
        const int start = node_start(prev, prev_pos, i, t);
        if (start && (ch == '\'' || ch == '"')) {
            for (i++; i < len; i++) {
                if (ch == '"' && t[i] == '\\')
                    i++;
                else if (t[i] == ch && !(ch == '\'' && i + 1 < len && t[i + 1] == '\'' && (i++, 1)))
                    break;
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
        if (ch == ':' && i + 1 < len && blank(t[i + 1]))
            key_ok = simple_key(t, i);
        trike_yaml_lift m = {0};
        size_t end;
        if (ch == '[' && prev == ':' && key_ok && start &&
            (end = matrix_at(t, len, i, &m, NULL)) != 0 && end - i >= TRIKE_YAML_LIFT_MIN) {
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
