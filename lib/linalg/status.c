/* Status codes and diagnostics: the messages of TRIKE_STATUS_LIST (trike/status.h). */
#include <stdio.h>
#include <string.h>
#include "linalg/text.h"
#include "trike/status.h"

const char *trike_strerror(int status)
{
    switch (status) {
#define TRIKE_STATUS_MSG_(name, value, msg) \
    case value:                             \
        return msg;
        TRIKE_STATUS_LIST(TRIKE_STATUS_MSG_)
#undef TRIKE_STATUS_MSG_
    default:
        return "unknown status";
    }
}

const char *trike_status_name(int status)
{
    switch (status) {
#define TRIKE_STATUS_ID_(name, value, msg) \
    case value:                            \
        return #name;
        TRIKE_STATUS_LIST(TRIKE_STATUS_ID_)
#undef TRIKE_STATUS_ID_
    default:
        return "TRIKE_UNKNOWN";
    }
}

void trike_diag_format(const trike_diag *diag, char *buf, unsigned long size)
{
    if (!buf || size == 0)
        return;
    if (!diag) {
        buf[0] = '\0';
        return;
    }
    /* one line, whatever the file name and message hold */
    char file[3 * sizeof diag->file], message[2 * sizeof diag->message];
    /* "-" is standard input; "-:46:3" read as a typo (issue 25) */
    trike_text_oneline(strcmp(diag->file, "-") ? diag->file : "<stdin>", file, sizeof file);
    trike_text_oneline(diag->message, message, sizeof message);
    if (diag->file[0] && diag->line > 0 && diag->column > 0)
        snprintf(buf, size, "%s:%d:%d: %s", file, diag->line, diag->column, message);
    else if (diag->file[0] && diag->line > 0)
        snprintf(buf, size, "%s:%d: %s", file, diag->line, message);
    else if (diag->file[0])
        snprintf(buf, size, "%s: %s", file, message);
    else
        snprintf(buf, size, "%s", message);
}

char *trike_text_oneline(const char *s, char *out, size_t cap)
{
    size_t k = 0;
    for (; s && *s && k + 1 < cap; s++) {
        const unsigned char c = (unsigned char)*s;
        char esc[5] = {0};
        if (c == '\n')
            memcpy(esc, "\\n", 2);
        else if (c == '\r')
            memcpy(esc, "\\r", 2);
        else if (c == '\t')
            memcpy(esc, "\\t", 2);
        else if (c < 0x20 || c == 0x7f)
            snprintf(esc, sizeof esc, "\\x%02x", c);
        if (!esc[0]) {
            out[k++] = (char)c;
            continue;
        }
        const size_t n = strlen(esc);
        if (k + n + 1 > cap)
            break;
        memcpy(out + k, esc, n);
        k += n;
    }
    out[k] = '\0';
    return out;
}
