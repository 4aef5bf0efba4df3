/* test_file.c: owt_file_read (owt/file.h): whole contents (NUL bytes kept, terminated one
 * past the end), across the buffer's growth, the size limit to the byte, a directory and a
 * missing file. */

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "owt/err.h"
#include "owt/file.h"

static void put(const char *path, const char *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    CHECK(f != NULL);
    if (f) {
        CHECK(fwrite(data, 1, n, f) == n);
        fclose(f);
    }
}

int main(void)
{
    char dir[] = "/tmp/owt_test_file_XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char path[256];
    snprintf(path, sizeof path, "%s/a", dir);

    char *text;
    size_t len;
    put(path, "ab\0cd", 5);
    CHECK_OK(owt_file_read(path, 5, &text, &len));
    CHECK(len == 5 && text && !memcmp(text, "ab\0cd", 6));
    free(text);
    CHECK(owt_file_read(path, 4, &text, &len) == -EFBIG);
    CHECK(text == NULL && len == 0);

    /* 200 000 bytes: the buffer (64 KiB at first) grows twice */
    size_t big = 200000;
    char *data = malloc(big);
    CHECK(data != NULL);
    if (data) {
        for (size_t i = 0; i < big; i++)
            data[i] = (char)(i * 7u + 1u);
        put(path, data, big);
        CHECK_OK(owt_file_read(path, big, &text, &len));
        CHECK(len == big && text && !memcmp(text, data, big) && text[big] == '\0');
        free(text);
        CHECK(owt_file_read(path, big - 1, &text, &len) == -EFBIG);
        CHECK(owt_file_read(path, 65536, &text, &len) == -EFBIG);
        free(data);
    }

    put(path, "", 0);
    CHECK_OK(owt_file_read(path, 0, &text, &len));
    CHECK(len == 0 && text && text[0] == '\0');
    free(text);

    CHECK(owt_file_read(dir, 100, &text, &len) == -EISDIR);
    CHECK(unlink(path) == 0);
    CHECK(owt_file_read(path, 100, &text, &len) == -ENOENT);
    CHECK(text == NULL);
    CHECK(rmdir(dir) == 0);
    return CHECK_DONE();
}
