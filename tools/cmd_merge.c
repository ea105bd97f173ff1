/* trike merge: join the JSON outputs of a sharded sweep into the single-run result
 * (docs/cli.md#merge). */
#include <stdlib.h>
#include <string.h>
#include "cli.h"

static const char usage[] =
    "usage: trike merge [MODEL.yaml] SHARD1.json SHARD2.json ... [--format table|csv|md|json]\n"
    "                   [-o FILE] [--set KEY=VALUE]\n"
    "Joins the outputs of trike sweep --shard 1/N .. N/N (same model, speeds and --set; in any\n"
    "order) into exactly what one trike sweep over all the speeds gives; the same for the shards\n"
    "of a --vary map or a --sample study, whose points are checked against the study's grid or\n"
    "seed. The shards' provenance\n"
    "is checked: shards of another model, --set, grid or trike version, and missing or repeated\n"
    "shards, are refused.\n";

/* The shards' provenance (trike/sweep.h): all of one run of this model and --set, each K of
   N exactly once; sorts sh and files by K. -1 when they may be merged, else the exit code. */
static int check_provenance(const cli_opts *o, const trike_model *model, trike_sweep *sh, const char **files, int nf)
{
    for (int i = 0; i < nf; i++) {
        const trike_sweep_provenance *p = &sh[i].prov, *p0 = &sh[0].prov;
        if (!p->present || p->nshard < 1)
            return cli_fail("merge: %s is not a shard (it records no K/N: give the outputs of trike sweep "
                            "--shard K/N)", files[i]);
        if (strcmp(p->version, p0->version))
            return cli_fail("merge: %s was made by trike %s, %s by trike %s: run every shard with one version",
                            files[i], p->version, files[0], p0->version);
        if (p->model_hash != p0->model_hash)
            return cli_fail("merge: %s and %s are of different models or --set ('%s' with '%s'; '%s' with '%s')",
                            files[0], files[i], p0->model, p0->set, p->model, p->set);
        if (p->grid_count != p0->grid_count || p->grid_hash != p0->grid_hash)
            return cli_fail("merge: %s and %s are parts of different speed grids (%d speeds %.15g..%.15g; %d "
                            "speeds %.15g..%.15g)", files[0], files[i], p0->grid_count, p0->grid_first,
                            p0->grid_last, p->grid_count, p->grid_first, p->grid_last);
        if (p->nshard != p0->nshard)
            return cli_fail("merge: %s is a shard of %d, %s of %d", files[0], p0->nshard, files[i], p->nshard);
    }
    const int N = sh[0].prov.nshard;
    for (int i = 0; i < nf; i++)
        for (int j = i + 1; j < nf; j++)
            if (sh[i].prov.shard == sh[j].prov.shard)
                return cli_fail("merge: shard %d/%d is given twice (%s and %s)", sh[i].prov.shard, N, files[i], files[j]);
    if (nf != N) {
        for (int k = 1; k <= N; k++) {
            int have = 0;
            for (int i = 0; i < nf; i++)
                have |= sh[i].prov.shard == k;
            if (!have)
                return cli_fail("merge: shard %d/%d is missing (%d of %d given)", k, N, nf, N);
        }
    }
    if (trike_model_hash(model) != sh[0].prov.model_hash) {
        char set[1024] = "";
        for (size_t k = 0; k < o->nov; k++) {
            const size_t at = strlen(set);
            snprintf(set + at, sizeof set - at, "%s%s=%s", k ? "; " : "", o->ov[k].key, o->ov[k].value);
        }
        return cli_fail("merge: the shards were computed for another model or --set (theirs: '%s' with %s%s%s; "
                        "here: '%s' with %s%s%s)", sh[0].prov.model, sh[0].prov.set[0] ? "'" : "",
                        sh[0].prov.set[0] ? sh[0].prov.set : "no --set", sh[0].prov.set[0] ? "'" : "",
                        trike_model_name(model), set[0] ? "'" : "", set[0] ? set : "no --set", set[0] ? "'" : "");
    }
    /* in the order of K, whatever the order given (part10.json sorts before part2.json) */
    for (int i = 1; i < nf; i++)
        for (int j = i; j > 0 && sh[j].prov.shard < sh[j - 1].prov.shard; j--) {
            trike_sweep t = sh[j];
            sh[j] = sh[j - 1];
            sh[j - 1] = t;
            const char *f = files[j];
            files[j] = files[j - 1];
            files[j - 1] = f;
        }
    return -1;
}

/* the file is a study's JSON (sweep --vary or --sample): its first key is "study" */
static int is_study(const char *path)
{
    FILE *fp = fopen(path, "rb");
    char head[256] = "";
    if (!fp)
        return 0;
    const size_t n = fread(head, 1, sizeof head - 1, fp);
    fclose(fp);
    head[n] = '\0';
    const char *q = strchr(head, '"');
    return q && !strncmp(q, "\"study\"", 7);
}

/* the shards of a study: checked (another model, study, seed, grid or version; a part missing,
   repeated, short or edited) and joined into what the single run writes */
static int merge_studies(cli_opts *o, const trike_model *model, const char **files, int nf)
{
    trike_vary *sh = calloc((size_t)nf, sizeof *sh), out = {0};
    int rc = sh ? TRIKE_OK : TRIKE_ENOMEM, nread = 0, code = -1;
    for (int i = 0; rc == TRIKE_OK && i < nf; i++) {
        trike_diag d = {0};
        if ((rc = trike_io_read_vary(files[i], &sh[i], &d)) != TRIKE_OK)
            code = cli_fail_diag(rc, &d);
        else
            nread++;
    }
    if (rc == TRIKE_OK && trike_model_hash(model) != sh[0].prov.model_hash) {
        code = cli_fail("merge: the shards were computed for another model or --set (theirs: '%s' with '%s')",
                        sh[0].prov.model, sh[0].prov.set[0] ? sh[0].prov.set : "no --set");
        rc = TRIKE_EINVAL;
    }
    if (rc == TRIKE_OK) {
        trike_diag d = {0};
        if ((rc = trike_vary_merge(sh, nf, &out, &d)) != TRIKE_OK)
            code = d.message[0] ? cli_fail("merge: %s", d.message) : cli_fail("merge: %s", trike_strerror(rc));
    }
    if (rc == TRIKE_OK && (code = cli_open_output(o)) < 0)
        code = cli_finish_output(o, trike_io_write_vary(&out, o->fmt, o->out), "merge");
    for (int i = 0; i < nread; i++)
        trike_vary_free(&sh[i]);
    free(sh);
    trike_vary_free(&out);
    return code;
}

int cmd_merge(int argc, char **argv)
{
    const char *files[256];
    int nf = 0, k = 1;
    char *args[256];
    args[0] = argv[0];
    /* the shards are the positional arguments ending in .json; an option's value (-o x.json)
     * is not one */
    static const char *const valued[] = {"-o", "--output", "--output-file", "-f", "--format",
                                         "-s", "--set"};
    for (int i = 1; i < argc; i++) {
        if (k >= 253 || nf >= 256)
            return cli_fail("merge: too many arguments (at most 253 options and 256 shards)");
        size_t len = strlen(argv[i]);
        int takes = 0;
        for (size_t q = 0; q < sizeof valued / sizeof valued[0]; q++)
            takes |= !strcmp(argv[i], valued[q]);
        if (takes && i + 1 < argc) {
            args[k++] = argv[i];
            args[k++] = argv[++i];
        } else if (argv[i][0] != '-' && len > 5 && !strcmp(argv[i] + len - 5, ".json")) {
            files[nf++] = argv[i];
        } else {
            args[k++] = argv[i];
        }
    }
    args[k] = NULL;
    cli_opts o = {0};
    int code = cli_parse(k, args, &o, 0, usage);
    if (code >= 0)
        return code;
    if (nf == 0)
        return cli_fail("merge: give the shards' JSON files (trike sweep --shard K/N -o shardK.json)");
    trike_model *model = NULL;
    if ((code = cli_load_model(&o, &model)) >= 0)
        return code;
    if (is_study(files[0])) {
        code = merge_studies(&o, model, files, nf);
        trike_model_free(model);
        return code;
    }
    trike_sweep *sh = calloc((size_t)nf, sizeof *sh), out = {0};
    int rc = sh ? TRIKE_OK : TRIKE_ENOMEM, nread = 0;
    for (int i = 0; rc == TRIKE_OK && i < nf; i++) {
        trike_diag d = {0};
        rc = trike_io_read_sweep_spooled(files[i], &sh[i], &d);
        if (rc != TRIKE_OK)
            code = cli_fail_diag(rc, &d);
        else
            nread++;
    }
    if (rc == TRIKE_OK && (code = check_provenance(&o, model, sh, files, nf)) >= 0)
        rc = TRIKE_EINVAL;
    if (rc == TRIKE_OK) {
        trike_diag d = {0};
        rc = trike_sweep_merge(model, sh, nf, &out, &d);
        if (rc == TRIKE_EINVAL)
            code = cli_fail("merge: the shards do not join (their eigenvalues differ at the speeds they share)");
        else if (rc == TRIKE_EIO) {
            cli_fail("merge: cannot write the merged points to a temporary file in %s",
                     getenv("TMPDIR") && getenv("TMPDIR")[0] ? getenv("TMPDIR") : "/tmp");
            code = EXIT_NUMERIC;
        } else if (rc != TRIKE_OK)
            code = d.message[0] ? cli_fail_diag(rc, &d) : cli_fail("merge: %s", trike_strerror(rc));
    }
    if (rc == TRIKE_OK && (code = cli_open_output(&o)) < 0) {
        rc = trike_io_write_sweep(&out, o.fmt, o.out);
        code = cli_finish_output(&o, rc, "merge");
    }
    for (int i = 0; i < nread; i++)
        trike_sweep_free(&sh[i]);
    free(sh);
    trike_sweep_free(&out);
    trike_model_free(model);
    return code;
}
