/* file.c: a whole input file read into memory (owt/file.h). */
#include "owt/file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

#include "owt/err.h"

int owt_file_read(const char *path, size_t max_B, char **text, size_t *len)
{
    *text = NULL;
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return -errno;
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(f);
        return -EISDIR;
    }
    size_t cap = 65536, n = 0;
    char *buf = malloc(cap + 1);
    int rc = buf ? 0 : OWT_E_NOMEM;
    while (!rc) {
        if (n == cap) {
            char *p = realloc(buf, cap * 2 + 1);
            if (!p) {
                rc = OWT_E_NOMEM;
                break;
            }
            buf = p;
            cap *= 2;
        }
        /* never more than max_B + 1 bytes: one past the limit tells a file too large */
        size_t want = cap - n < max_B + 1 - n ? cap - n : max_B + 1 - n;
        size_t got = fread(buf + n, 1, want, f);
        n += got;
        if (n > max_B) {
            rc = -EFBIG;
        } else if (got == 0) {
            if (ferror(f))
                rc = -EIO;
            break;
        }
    }
    fclose(f);
    if (rc) {
        free(buf);
        return rc;
    }
    buf[n] = '\0';
    *text = buf;
    *len = n;
    return 0;
}
