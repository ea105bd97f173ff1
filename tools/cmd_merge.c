/* trike merge: join the JSON outputs of a sharded sweep into the single-run result
 * (docs/cli.md#merge). */
#include <stdlib.h>
#include <string.h>
#include "cli.h"

static const char usage[] =
    "usage: trike merge [MODEL.yaml] SHARD1.json SHARD2.json ... [--format table|csv|md|json]\n"
    "                   [-o FILE] [--set KEY=VALUE]\n"
    "Joins the outputs of trike sweep --shard 1/N .. N/N (same model, speeds and --set) into\n"
    "exactly what one trike sweep over all the speeds gives.\n";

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
    trike_sweep *sh = calloc((size_t)nf, sizeof *sh), out = {0};
    int rc = sh ? TRIKE_OK : TRIKE_ENOMEM, nread = 0;
    for (int i = 0; rc == TRIKE_OK && i < nf; i++) {
        trike_diag d = {0};
        rc = trike_sweep_read_json_spooled(files[i], &sh[i], &d);
        if (rc != TRIKE_OK)
            code = cli_fail_diag(rc, &d);
        else
            nread++;
    }
    if (rc == TRIKE_OK) {
        trike_diag d = {0};
        rc = trike_sweep_merge(model, sh, nf, &out, &d);
        if (rc == TRIKE_EINVAL)
            code = cli_fail("merge: the shards do not join (give them in order 1/N .. N/N, from the same "
                            "model, speeds and --set)");
        else if (rc == TRIKE_EIO) {
            cli_fail("merge: cannot write the merged points to a temporary file in %s",
                     getenv("TMPDIR") && getenv("TMPDIR")[0] ? getenv("TMPDIR") : "/tmp");
            code = EXIT_NUMERIC;
        } else if (rc != TRIKE_OK)
            code = d.message[0] ? cli_fail_diag(rc, &d) : cli_fail("merge: %s", trike_strerror(rc));
    }
    if (rc == TRIKE_OK && (code = cli_open_output(&o)) < 0) {
        rc = trike_sweep_write(&out, o.fmt, o.out);
        code = cli_finish_output(&o, rc, "merge");
    }
    for (int i = 0; i < nread; i++)
        trike_sweep_free(&sh[i]);
    free(sh);
    trike_sweep_free(&out);
    trike_model_free(model);
    return code;
}
