/* The study reader (trike merge's input for --vary maps and --sample studies): any input is
 * read or refused with one line; what is read writes back as JSON that reads back to the same
 * bytes. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "fuzz.h"
#include "trike/trike.h"

static char *written(const trike_vary *v, size_t *len)
{
    char *text = NULL;
    FILE *fp = open_memstream(&text, len);
    if (!fp)
        return NULL;
    const int rc = trike_io_write_vary(v, TRIKE_FORMAT_JSON, fp);
    fclose(fp);
    if (rc != TRIKE_OK) {
        free(text);
        return NULL;
    }
    return text;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 1 << 20)
        return 0;
    char path[32];
    int fd = fz_file(data, size, path);
    if (fd < 0)
        return 0;
    trike_vary v;
    trike_diag d = {0};
    int rc = trike_io_read_vary(path, &v, &d);
    if (rc != TRIKE_OK) {
        FZ_ONE_LINE(d.message[0] ? d.message : trike_strerror(rc));
    } else {
        size_t len = 0, len2 = 0;
        char *text = written(&v, &len);
        FZ_ASSERT(text != NULL, "a study read cannot be written");
        char p2[32];
        int fd2 = fz_file(text, len, p2);
        trike_vary back;
        if (fd2 >= 0) {
            rc = trike_io_read_vary(p2, &back, &d);
            FZ_ASSERT(rc == TRIKE_OK, "a written study is unreadable: %s", d.message);
            char *text2 = written(&back, &len2);
            FZ_ASSERT(text2 && len2 == len && !memcmp(text, text2, len), "a written study reads back otherwise");
            free(text2);
            trike_vary_free(&back);
            close(fd2);
        }
        free(text);
        trike_vary_free(&v);
    }
    close(fd);
    return 0;
}
