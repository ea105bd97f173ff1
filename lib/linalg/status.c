/* Status codes and diagnostics: the messages of TRIKE_STATUS_LIST (trike/status.h). */
#include <stdio.h>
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
    if (diag->file[0] && diag->line > 0 && diag->column > 0)
        snprintf(buf, size, "%s:%d:%d: %s", diag->file, diag->line, diag->column, diag->message);
    else if (diag->file[0] && diag->line > 0)
        snprintf(buf, size, "%s:%d: %s", diag->file, diag->line, diag->message);
    else if (diag->file[0])
        snprintf(buf, size, "%s: %s", diag->file, diag->message);
    else
        snprintf(buf, size, "%s", diag->message);
}
