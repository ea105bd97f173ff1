/* trike check's reports: a table (text, Markdown, CSV), JSON, and JUnit XML (trike/check.h). */
#include <stdio.h>
#include "io/format.h"
#include "io/json.h"
#include "trike/check.h"

static const char *status_text(trike_check_status s)
{
    return s == TRIKE_CHECK_PASS ? "ok" : s == TRIKE_CHECK_FAIL ? "FAIL" : s == TRIKE_CHECK_MISSING ? "MISSING" : "NEW";
}

int trike_check_write(const trike_check_result *res, trike_format fmt, FILE *fp)
{
    if (fmt == TRIKE_FORMAT_JSON) {
        trike_json j;
        if (trike_json_begin(&j) != TRIKE_OK)
            return TRIKE_ENOMEM;
        struct fy_node *o = trike_json_map(&j), *rows = trike_json_seq(&j);
        for (int i = 0; i < res->nrows; i++) {
            const trike_check_row *r = &res->rows[i];
            struct fy_node *m = trike_json_map(&j);
            trike_json_put(&j, m, "name", trike_json_str(&j, r->name));
            trike_json_put(&j, m, "expected", trike_json_num(&j, r->expected));
            trike_json_put(&j, m, "actual", trike_json_num(&j, r->actual));
            trike_json_put(&j, m, "tolerance", trike_json_num(&j, r->tolerance));
            trike_json_put(&j, m, "status", trike_json_str(&j, status_text(r->status)));
            trike_json_push(&j, rows, m);
        }
        trike_json_put(&j, o, "passed", trike_json_bool(&j, res->nfail == 0));
        trike_json_put(&j, o, "failures", trike_json_int(&j, res->nfail));
        trike_json_put(&j, o, "checks", rows);
        return trike_json_finish(&j, o, fp);
    }
    static const char *const hdr[] = {"", "quantity", "expected", "actual", "difference", "tolerance"};
    trike_table *t;
    int rc = trike_table_alloc(&t, 6, hdr);
    for (int k = 2; k < 6 && rc == TRIKE_OK; k++)
        trike_table_set_numeric(t, k);
    const int dg = fmt == TRIKE_FORMAT_CSV ? TRIKE_FMT_EXACT : 6;
    for (int i = 0; rc == TRIKE_OK && i < res->nrows; i++) {
        const trike_check_row *r = &res->rows[i];
        char c[6][160];
        const char *cells[6] = {c[0], c[1], c[2], c[3], c[4], c[5]};
        snprintf(c[0], sizeof c[0], "%s", status_text(r->status));
        snprintf(c[1], sizeof c[1], "%s", r->name);
        trike_fmt_num(c[2], sizeof c[2], r->expected, dg);
        trike_fmt_num(c[3], sizeof c[3], r->actual, dg);
        trike_fmt_num(c[4], sizeof c[4], r->actual - r->expected, dg);
        trike_fmt_num(c[5], sizeof c[5], r->tolerance, dg);
        rc = trike_table_add_row(t, cells);
    }
    if (rc == TRIKE_OK)
        rc = trike_table_write(t, fmt, fp);
    if (rc == TRIKE_OK && fmt != TRIKE_FORMAT_CSV)
        fprintf(fp, "\n%d of %d checks %s\n", res->nfail ? res->nfail : res->nrows, res->nrows,
                res->nfail ? "FAILED" : "passed");
    trike_table_free(t);
    return rc;
}

static void xml_text(FILE *fp, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '<': fputs("&lt;", fp); break;
        case '>': fputs("&gt;", fp); break;
        case '&': fputs("&amp;", fp); break;
        case '"': fputs("&quot;", fp); break;
        case '\'': fputs("&apos;", fp); break;
        default:
            if ((unsigned char)*s >= 0x20 || *s == '\t')
                fputc(*s, fp);
        }
    }
}

int trike_check_write_junit(const trike_check_result *res, const char *suite, FILE *fp)
{
    fprintf(fp, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"trike check\" tests=\"%d\" failures=\"%d\">\n",
            res->nrows, res->nfail);
    fputs("  <testsuite name=\"", fp);
    xml_text(fp, suite);
    fprintf(fp, "\" tests=\"%d\" failures=\"%d\" errors=\"0\" skipped=\"0\">\n", res->nrows, res->nfail);
    for (int i = 0; i < res->nrows; i++) {
        const trike_check_row *r = &res->rows[i];
        fputs("    <testcase classname=\"", fp);
        xml_text(fp, suite);
        fputs("\" name=\"", fp);
        xml_text(fp, r->name);
        fputs("\"", fp);
        if (r->status == TRIKE_CHECK_PASS) {
            fputs("/>\n", fp);
            continue;
        }
        char msg[400];
        if (r->status == TRIKE_CHECK_FAIL)
            snprintf(msg, sizeof msg, "expected %.10g, got %.10g: difference %.3g beyond tolerance %.3g", r->expected,
                     r->actual, r->actual - r->expected, r->tolerance);
        else if (r->status == TRIKE_CHECK_MISSING)
            snprintf(msg, sizeof msg, "expected at %.10g, not found", r->expected);
        else
            snprintf(msg, sizeof msg, "not in the baseline (actual %.10g)", r->actual);
        fputs(">\n      <failure message=\"", fp);
        xml_text(fp, msg);
        fprintf(fp, "\" type=\"%s\"/>\n    </testcase>\n", status_text(r->status));
    }
    fputs("  </testsuite>\n</testsuites>\n", fp);
    return ferror(fp) ? TRIKE_EIO : TRIKE_OK;
}
