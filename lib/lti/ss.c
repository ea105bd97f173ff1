/* State-space systems and name lists (trike/ss.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "trike/ss.h"
#include "trike/status.h"

static char *dup_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

int trike_names_alloc(trike_names *names, int count, const char *prefix)
{
    names->count = 0;
    names->name = NULL;
    if (count < 0)
        return TRIKE_EINVAL;
    if (count == 0)
        return TRIKE_OK;
    names->name = calloc((size_t)count, sizeof(char *));
    if (!names->name)
        return TRIKE_ENOMEM;
    names->count = count;
    for (int i = 0; i < count; i++) {
        char buf[64];
        snprintf(buf, sizeof buf, "%s%d", prefix ? prefix : "", i + 1);
        names->name[i] = dup_string(buf);
        if (!names->name[i]) {
            trike_names_free(names);
            return TRIKE_ENOMEM;
        }
    }
    return TRIKE_OK;
}

int trike_names_set(trike_names *names, int i, const char *s)
{
    if (i < 0 || i >= names->count || !s)
        return TRIKE_EINVAL;
    char *d = dup_string(s);
    if (!d)
        return TRIKE_ENOMEM;
    free(names->name[i]);
    names->name[i] = d;
    return TRIKE_OK;
}

int trike_names_find(const trike_names *names, const char *s)
{
    for (int i = 0; i < names->count; i++)
        if (strcmp(names->name[i], s) == 0)
            return i;
    return -1;
}

int trike_names_copy(const trike_names *src, trike_names *dst)
{
    int rc = trike_names_alloc(dst, src->count, "");
    for (int i = 0; rc == TRIKE_OK && i < src->count; i++)
        rc = trike_names_set(dst, i, src->name[i]);
    if (rc != TRIKE_OK)
        trike_names_free(dst);
    return rc;
}

void trike_names_free(trike_names *names)
{
    if (!names)
        return;
    for (int i = 0; i < names->count; i++)
        free(names->name[i]);
    free(names->name);
    names->name = NULL;
    names->count = 0;
}

int trike_ss_alloc(trike_ss *sys, int n, int m, int p, int descriptor)
{
    memset(sys, 0, sizeof *sys);
    if (n < 0 || m < 0 || p < 0)
        return TRIKE_EINVAL;
    int rc = TRIKE_OK;
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&sys->A, n, n);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&sys->B, n, m);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&sys->C, p, n);
    if (rc == TRIKE_OK) rc = trike_mat_alloc(&sys->D, p, m);
    if (rc == TRIKE_OK && descriptor) {
        rc = trike_mat_alloc(&sys->E, n, n);
        if (rc == TRIKE_OK)
            trike_mat_set_identity(&sys->E);
    }
    if (rc == TRIKE_OK) rc = trike_names_alloc(&sys->states, n, "x");
    if (rc == TRIKE_OK) rc = trike_names_alloc(&sys->inputs, m, "w");
    if (rc == TRIKE_OK) rc = trike_names_alloc(&sys->outputs, p, "y");
    if (rc != TRIKE_OK) {
        trike_ss_free(sys);
        return rc;
    }
    sys->n = n;
    sys->m = m;
    sys->p = p;
    return TRIKE_OK;
}

void trike_ss_free(trike_ss *sys)
{
    if (!sys)
        return;
    trike_mat_free(&sys->A);
    trike_mat_free(&sys->B);
    trike_mat_free(&sys->C);
    trike_mat_free(&sys->D);
    trike_mat_free(&sys->E);
    trike_names_free(&sys->states);
    trike_names_free(&sys->inputs);
    trike_names_free(&sys->outputs);
    sys->n = sys->m = sys->p = 0;
}

int trike_ss_channel(const trike_ss *sys, int input, int output, trike_ss *siso)
{
    const int n = sys->n;
    if (siso->n != n || siso->m != 1 || siso->p != 1)
        return TRIKE_EDIM;
    if (input < 0 || input >= sys->m || output < 0 || output >= sys->p)
        return TRIKE_EINVAL;
    if (sys->E.data)
        return TRIKE_ENOTSUP;
    trike_mat_copy(&sys->A, &siso->A);
    for (int i = 0; i < n; i++) {
        TRIKE_MAT_AT(siso->B, i, 0) = TRIKE_MAT_AT(sys->B, i, input);
        TRIKE_MAT_AT(siso->C, 0, i) = TRIKE_MAT_AT(sys->C, output, i);
    }
    TRIKE_MAT_AT(siso->D, 0, 0) = TRIKE_MAT_AT(sys->D, output, input);
    return TRIKE_OK;
}
