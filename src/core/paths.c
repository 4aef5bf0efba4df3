/* paths.c: the search for the project's data files (see owt/paths.h). */
#include "owt/paths.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "owt/err.h"

static int try_path(char *buf, size_t size, const char *dir, const char *mid, const char *rel)
{
    int n = snprintf(buf, size, "%s%s%s", dir, mid, rel);
    return n > 0 && (size_t)n < size && access(buf, R_OK) == 0;
}

int owt_data_find(const char *rel, char *buf, size_t size)
{
    if (!rel || !buf || size == 0)
        return OWT_E_RANGE;
    const char *env = getenv("OWT_DATA_ROOT");
    if (env && *env && rel[0] != '/' && try_path(buf, size, env, "/", rel))
        return 0;
    if (try_path(buf, size, "", "", rel))
        return 0;
    if (rel[0] != '/') {
        char exe[PATH_MAX];
        ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
        if (n > 0) {
            exe[n] = '\0';
            char *slash = strrchr(exe, '/');
            if (slash) {
                *slash = '\0';
                if (try_path(buf, size, exe, "/../share/owt-hil/", rel))
                    return 0;
                if (try_path(buf, size, exe, "/../", rel))
                    return 0;
            }
        }
    }
    snprintf(buf, size, "%s", rel);
    return OWT_E_NOTFOUND;
}
