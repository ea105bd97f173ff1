/* Baselines: checked, updated, and the update checked again, which must pass wherever the
 * update could carry every row over (no NEW or MISSING rows): --update then check. */
#include <string.h>
#include <unistd.h>
#include "fuzz.h"
#include "trike/trike.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 1 << 16)
        return 0;
    char path[32];
    int fd = fz_file(data, size, path);
    if (fd < 0)
        return 0;
    char *upd = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&upd, &len);
    trike_check_result res = {0};
    trike_diag d = {0};
    int rc = fp ? trike_check_run(path, NULL, 0, &res, fp, &d) : TRIKE_ENOMEM;
    if (fp)
        fclose(fp);
    if (rc != TRIKE_OK && rc != TRIKE_ENOMEM) {
        FZ_ONE_LINE(d.message[0] ? d.message : trike_strerror(rc));
    } else if (rc == TRIKE_OK) {
        int carried = 1;
        for (int i = 0; i < res.nrows; i++)
            carried &= res.rows[i].status != TRIKE_CHECK_NEW && res.rows[i].status != TRIKE_CHECK_MISSING;
        if (carried && len > 0) {
            char p2[32];
            int fd2 = fz_file(upd, len, p2);
            trike_check_result again = {0};
            trike_diag d2 = {0};
            if (fd2 >= 0) {
                rc = trike_check_run(p2, NULL, 0, &again, NULL, &d2);
                FZ_ASSERT(rc == TRIKE_OK, "the updated baseline is unreadable: %s\n%s", d2.message, upd);
                FZ_ASSERT(again.nfail == 0, "the updated baseline fails %d of %d rows\n%s", again.nfail, again.nrows, upd);
                trike_check_free(&again);
                close(fd2);
            }
        }
        trike_check_free(&res);
    }
    free(upd);
    close(fd);
    return 0;
}
