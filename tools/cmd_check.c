/* trike check: compare modes, critical speeds and margins against a baseline (docs/ci.md). */
#include <limits.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "cli.h"

static const char usage[] =
    "usage: trike check BASELINE.yaml [--junit FILE] [--update [--prune]] [--format ...] [-o FILE] [--set KEY=VALUE]\n"
    "       trike check --init [MODEL.yaml] [--speeds U1,U2,...] [-o BASELINE.yaml]\n"
    "Recomputes the baseline's modes (matched by shape and eigenvalue, or by label where the\n"
    "baseline records no shapes), critical speeds and margins and compares them with their\n"
    "tolerances. Exit 0 when all hold, 1 when any does not (or a mode disappeared or\n"
    "appeared), 2 for a malformed baseline or model. --update edits the expected values where\n"
    "they stand (comments, layout and tolerances kept), and with --prune leaves out the rows\n"
    "that are MISSING (a mode or critical speed the model no longer has); --init writes a new\n"
    "baseline for a model with default tolerances.\n";

/* the model's path relative to the directory of the baseline being written (baselines refer
 * to their model relative to themselves) */
static void relative_ref(const char *model, const char *baseline, char *out, size_t size)
{
    char m[4096], b[4096], bdir[4096];
    snprintf(out, size, "%s", model);
    if (!baseline || !realpath(model, m))
        return;
    snprintf(bdir, sizeof bdir, "%s", baseline);
    char *slash = strrchr(bdir, '/');
    if (slash)
        *slash = '\0';
    else
        snprintf(bdir, sizeof bdir, ".");
    if (!realpath(bdir, b))
        return;
    size_t common = 0, i = 0;
    while (m[i] && b[i] && m[i] == b[i]) {
        if (m[i] == '/')
            common = i;
        i++;
    }
    if (!b[i] && m[i] == '/')
        common = i;
    out[0] = '\0';
    for (const char *p = b + common; *p; p++)
        if (*p == '/')
            strncat(out, "../", size - strlen(out) - 1);
    strncat(out, m + common + 1, size - strlen(out) - 1);
}

/* rows --update cannot carry over: a baseline mode not found (MISSING, unless --prune left
   it out), a mode not in the baseline (NEW); the baseline needs --init again */
static int unmatched(const trike_check_result *res, int prune)
{
    for (int i = 0; i < res->nrows; i++)
        if ((res->rows[i].status == TRIKE_CHECK_MISSING && !prune) || res->rows[i].status == TRIKE_CHECK_NEW)
            return 1;
    return 0;
}

int cmd_check(int argc, char **argv)
{
    const char *junit = NULL;
    int init = 0, update = 0, prune = 0, k = 1;
    char *args[256];
    args[0] = argv[0];
    for (int i = 1; i < argc; i++) {
        if (k >= 255)
            return cli_fail("%s: too many arguments (at most 254)", argv[0]);
        if (!strcmp(argv[i], "--junit") && i + 1 < argc)
            junit = argv[++i];
        else if (!strcmp(argv[i], "--init"))
            init = 1;
        else if (!strcmp(argv[i], "--update"))
            update = 1;
        else if (!strcmp(argv[i], "--prune"))
            prune = 1;
        else
            args[k++] = argv[i];
    }
    args[k] = NULL;
    cli_opts o = {0};
    int code = cli_parse(k, args, &o, CLI_SPEED, usage);
    if (code >= 0)
        return code;
    if (init && (junit || update))
        return cli_fail("check: --init writes a baseline; --junit and --update go with a check of one");
    if (!init && o.speed)
        return cli_fail("check: --speeds goes with --init (a baseline has its own speeds)");
    if (init) {
        trike_model *model = NULL;
        double *u = NULL;
        int nu = 0;
        if ((code = cli_load_model(&o, &model)) >= 0)
            return code;
        if ((code = cli_speeds(&o, model, &u, &nu)) < 0 && (code = cli_open_output(&o)) < 0) {
            char ref[4096] = "default";
            if (o.model_path)
                relative_ref(o.model_path, o.out_path, ref, sizeof ref);
            trike_diag d = {0};
            int rc = trike_check_init_set(model, ref, o.ov, o.nov, u, nu, o.out, &d);
            code = rc != TRIKE_OK && rc != TRIKE_EIO && d.message[0] ? cli_close_output(&o, cli_fail_diag(rc, &d))
                                                                   : cli_finish_output(&o, rc, "check --init");
        }
        free(u);
        trike_model_free(model);
        return code;
    }
    if (!o.model_path)
        return cli_fail("check: give the baseline file (or --init to write one)");
    trike_check_result res;
    trike_diag d = {0};
    FILE *up = NULL;
    /* --update writes the baseline as -o writes a file: a temporary file beside it (beside
       the file a link points at), checked, then renamed, keeping the file's mode */
    cli_opts uo = o;
    if (update) {
        /* the baseline is rewritten in place: a pipe (cat b.yaml | trike check /dev/stdin
           --update, <(...)) would hang on its own write end, '-' would become a file named '-' */
        struct stat st;
        if (!strcmp(o.model_path, "-") || stat(o.model_path, &st) != 0 || !S_ISREG(st.st_mode))
            return cli_fail("check: --update rewrites the baseline file in place; '%s' is %s", o.model_path,
                            !strcmp(o.model_path, "-") ? "standard input" : "not a regular file (a pipe, a device?)");
        uo.out_path = o.model_path;
        uo.out = NULL;
        uo.fmt = TRIKE_FORMAT_TABLE;
        if ((code = cli_open_output(&uo)) >= 0)
            return code;
        up = uo.out;
    }
    if (prune && !update)
        return cli_fail("check: --prune goes with --update (it leaves the MISSING rows out of the rewritten baseline)");
    int rc = trike_check_run_flags(o.model_path, o.ov, o.nov, &res, up, prune ? TRIKE_CHECK_PRUNE : 0, &d);
    if (up) {
        const int ucode = cli_close_output(&uo, rc == TRIKE_OK ? EXIT_OK : EXIT_USAGE);
        if (rc == TRIKE_OK && ucode != EXIT_OK) {
            trike_check_free(&res);
            return ucode;
        }
    }
    if (rc != TRIKE_OK)
        return cli_fail_diag(rc, &d);
    if ((code = cli_open_output(&o)) < 0) {
        rc = trike_check_write(&res, o.fmt, o.out);
        if (rc == TRIKE_EIO && ferror(o.out)) /* a failed write: reported by the close, exit 3 */
            code = cli_close_output(&o, EXIT_OK);
        else
            code = cli_close_output(&o, rc == TRIKE_OK ? (res.nfail && (!update || unmatched(&res, prune)) ? EXIT_CHECK : EXIT_OK)
                                                       : cli_fail("check: %s", trike_strerror(rc)));
    }
    if (junit) {
        FILE *fp = fopen(junit, "w");
        if (!fp) {
            code = cli_fail("check: cannot write %s: %s", junit, strerror(errno));
        } else {
            const int wrc = trike_check_write_junit(&res, o.model_path, fp);
            errno = 0;
            const int cerr = fclose(fp) != 0 ? errno : 0;
            if (wrc != TRIKE_OK || cerr) { /* the file exists but its writing failed: exit 3 */
                cli_fail("check: writing %s failed%s%s", junit, cerr ? ": " : "", cerr ? strerror(cerr) : "");
                code = EXIT_NUMERIC;
            }
        }
    }
    trike_check_free(&res);
    return code;
}
