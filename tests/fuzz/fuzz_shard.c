/* The shard reader (trike merge's input), in memory and spooled: both read the same sweep,
 * and what is read writes back as JSON that reads back the same. */
#include <string.h>
#include <unistd.h>
#include "fuzz.h"
#include "trike/trike.h"

static int same(const trike_sweep *a, const trike_sweep *b)
{
    if (a->n != b->n || a->npts != b->npts || a->ncrit != b->ncrit)
        return 0;
    double ua, ub;
    double complex ea, eb;
    for (int k = 0; k < a->npts; k++) {
        if (trike_sweep_points(a, k, 1, &ua, NULL) != TRIKE_OK || trike_sweep_points(b, k, 1, &ub, NULL) != TRIKE_OK ||
            memcmp(&ua, &ub, sizeof ua) != 0)
            return 0;
        for (int q = 0; q < a->n; q++)
            if (trike_sweep_branch(a, q, k, 1, &ea) != TRIKE_OK || trike_sweep_branch(b, q, k, 1, &eb) != TRIKE_OK ||
                memcmp(&ea, &eb, sizeof ea) != 0)
                return 0;
    }
    for (int i = 0; i < a->ncrit; i++)
        if (a->crit[i].branch != b->crit[i].branch || a->crit[i].kind != b->crit[i].kind ||
            memcmp(&a->crit[i].speed, &b->crit[i].speed, sizeof a->crit[i].speed) != 0)
            return 0;
    for (int q = 0; q < a->n; q++)
        if (strcmp(a->label[q], b->label[q]))
            return 0;
    return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 1 << 20)
        return 0;
    char path[32];
    int fd = fz_file(data, size, path);
    if (fd < 0)
        return 0;
    trike_sweep mem, sp;
    trike_diag d = {0}, ds = {0};
    int rc = trike_io_read_sweep(path, &mem, &d), rs = trike_io_read_sweep_spooled(path, &sp, &ds);
    FZ_ASSERT(rc == rs, "in memory %d, spooled %d", rc, rs);
    if (rc != TRIKE_OK) {
        FZ_ONE_LINE(d.message[0] ? d.message : trike_strerror(rc));
    } else {
        FZ_ASSERT(same(&mem, &sp), "the spooled read differs");
        /* what was read writes back, and reads back the same */
        char *text = NULL;
        size_t len = 0;
        FILE *fp = open_memstream(&text, &len);
        if (fp && trike_io_write_sweep(&mem, TRIKE_FORMAT_JSON, fp) == TRIKE_OK) {
            fclose(fp);
            fp = NULL;
            char p2[32];
            int fd2 = fz_file(text, len, p2);
            trike_sweep back;
            if (fd2 >= 0) {
                rc = trike_io_read_sweep(p2, &back, &d);
                FZ_ASSERT(rc == TRIKE_OK, "a written sweep is unreadable: %s", d.message);
                FZ_ASSERT(same(&mem, &back), "a written sweep reads back otherwise");
                trike_sweep_free(&back);
                close(fd2);
            }
        }
        if (fp)
            fclose(fp);
        free(text);
        trike_sweep_free(&mem);
        trike_sweep_free(&sp);
    }
    close(fd);
    return 0;
}
