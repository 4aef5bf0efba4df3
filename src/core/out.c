/* out.c: output files that never follow a symbolic link nor replace a file silently
 * (owt/out.h). */

#include "owt/out.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int fail(struct owt_diag *d, int err, const char *path, const char *what)
{
    return owt_diag_set(d, -err, path, 0, "%s: %s", what, strerror(err));
}

/* What is at path now: 0 nothing, 1 a file we would replace (regular or symbolic link),
 * 2 a device or FIFO written in place, or a negative error. */
static int probe(const char *path, unsigned flags, struct owt_diag *d)
{
    struct stat st;
    if (lstat(path, &st) != 0) {
        if (errno == ENOENT)
            return 0;
        return fail(d, errno, path, "cannot write");
    }
    if (S_ISDIR(st.st_mode))
        return owt_diag_set(d, -EISDIR, path, 0, "is a directory, not an output file");
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))
        return 2;
    if (!(flags & OWT_OUT_FORCE))
        return owt_diag_set(d, -EEXIST, path, 0, "%s (use --force to replace it)",
                            S_ISLNK(st.st_mode) ? "exists as a symbolic link" : "exists");
    return 1;
}

int owt_out_check(const char *path, unsigned flags, struct owt_diag *d)
{
    if (!path || !*path)
        return owt_diag_set(d, -EINVAL, "output", 0, "empty output path");
    if (strlen(path) >= OWT_OUT_PATH_MAX)
        return fail(d, ENAMETOOLONG, "output", "path too long");
    int rc = probe(path, flags, d);
    if (rc != 0)
        return rc < 0 ? rc : 0;
    /* a new file: its directory must exist */
    char dir[OWT_OUT_PATH_MAX];
    const char *slash = strrchr(path, '/');
    if (!slash)
        return 0;
    size_t n = slash == path ? 1 : (size_t)(slash - path);
    memcpy(dir, path, n);
    dir[n] = '\0';
    struct stat st;
    if (stat(dir, &st) != 0)
        return fail(d, errno, path, "cannot write: its directory");
    if (!S_ISDIR(st.st_mode))
        return fail(d, ENOTDIR, path, "cannot write: its directory");
    return 0;
}

static int open_excl(const char *path)
{
    return open(path, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY, 0666);
}

int owt_out_open(struct owt_out *o, const char *path, unsigned flags, struct owt_diag *d)
{
    memset(o, 0, sizeof *o);
    o->flags = flags;
    int rc = owt_out_check(path, flags, d);
    if (rc < 0)
        return rc;
    memcpy(o->path, path, strlen(path) + 1);
    int fd;
    int kind = probe(path, flags, d);
    if (kind < 0)
        return kind;
    if (kind == 2) {
        o->special = 1;
        fd = open(path, O_WRONLY | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY);
        if (fd < 0)
            return fail(d, errno, path, "cannot write");
    } else if (flags & OWT_OUT_DIRECT) {
        if (kind == 1 && unlink(path) != 0 && errno != ENOENT)
            return fail(d, errno, path, "cannot replace");
        fd = open_excl(path);
        if (fd < 0)
            return errno == EEXIST ? owt_diag_set(d, -EEXIST, path, 0, "appeared while opening it")
                                   : fail(d, errno, path, "cannot write");
    } else {
        snprintf(o->tmp, sizeof o->tmp, "%s.part", path);
        fd = open_excl(o->tmp);
        if (fd < 0 && errno == EEXIST && (flags & OWT_OUT_FORCE)) {
            if (unlink(o->tmp) != 0 && errno != ENOENT)
                return fail(d, errno, o->tmp, "cannot remove");
            fd = open_excl(o->tmp);
        }
        if (fd < 0) {
            int err = errno;
            o->tmp[0] = '\0';
            if (err == EEXIST)
                return owt_diag_set(d, -EEXIST, path, 0,
                                    "its temporary %s.part exists (left by an interrupted run?): "
                                    "remove it or use --force",
                                    path);
            return fail(d, err, path, "cannot write");
        }
    }
    o->f = fdopen(fd, "w");
    if (!o->f) {
        int err = errno;
        close(fd);
        if (o->tmp[0])
            unlink(o->tmp);
        o->tmp[0] = '\0';
        return fail(d, err, path, "cannot write");
    }
    return 0;
}

void owt_out_abort(struct owt_out *o)
{
    if (!o)
        return;
    if (o->f)
        fclose(o->f);
    o->f = NULL;
    if (o->tmp[0])
        unlink(o->tmp);
    o->tmp[0] = '\0';
}

int owt_out_commit(struct owt_out *o, struct owt_diag *d)
{
    if (!o->f)
        return owt_diag_set(d, -EBADF, o->path[0] ? o->path : "output", 0, "not open");
    int err = 0;
    if (fflush(o->f) != 0 || ferror(o->f))
        err = errno ? errno : EIO;
    if (fclose(o->f) != 0 && !err)
        err = errno ? errno : EIO;
    o->f = NULL;
    if (err) {
        owt_out_abort(o);
        return fail(d, err, o->path, "writing failed");
    }
    if (!o->tmp[0])
        return 0; /* DIRECT or a device: written in place */
    if (o->flags & OWT_OUT_FORCE) {
        if (rename(o->tmp, o->path) != 0) {
            err = errno;
            owt_out_abort(o);
            return fail(d, err, o->path, "cannot replace");
        }
    } else if (link(o->tmp, o->path) == 0) {
        unlink(o->tmp);
    } else if (errno == EEXIST) {
        owt_out_abort(o);
        return owt_diag_set(d, -EEXIST, o->path, 0, "appeared while it was written (not replaced)");
    } else {
        /* a file system without hard links: check again, then rename */
        struct stat st;
        if (lstat(o->path, &st) == 0) {
            owt_out_abort(o);
            return owt_diag_set(d, -EEXIST, o->path, 0,
                                "appeared while it was written (not replaced)");
        }
        if (rename(o->tmp, o->path) != 0) {
            err = errno;
            owt_out_abort(o);
            return fail(d, err, o->path, "cannot create");
        }
    }
    o->tmp[0] = '\0';
    return 0;
}

int owt_out_dir(const char *path, unsigned flags, struct owt_diag *d)
{
    if (!path || !*path)
        return owt_diag_set(d, -EINVAL, "output", 0, "empty output directory");
    /* "link/" would make lstat() follow the link: trailing slashes dropped */
    char dir[OWT_OUT_PATH_MAX];
    size_t n = strlen(path);
    if (n >= sizeof dir)
        return fail(d, ENAMETOOLONG, "output", "path too long");
    memcpy(dir, path, n + 1);
    while (n > 1 && dir[n - 1] == '/')
        dir[--n] = '\0';
    if (mkdir(dir, 0777) == 0)
        return 0;
    if (errno != EEXIST)
        return fail(d, errno, dir, "cannot create the output directory");
    struct stat st;
    if (lstat(dir, &st) != 0)
        return fail(d, errno, dir, "cannot use the output directory");
    if (S_ISLNK(st.st_mode))
        return owt_diag_set(d, -ELOOP, dir, 0,
                            "the output directory is a symbolic link (give its target)");
    if (!S_ISDIR(st.st_mode))
        return owt_diag_set(d, -ENOTDIR, dir, 0, "exists and is not a directory");
    if (flags & OWT_OUT_FORCE)
        return 0;
    DIR *dp = opendir(dir);
    if (!dp)
        return fail(d, errno, dir, "cannot read the output directory");
    int empty = 1;
    struct dirent *e;
    while ((e = readdir(dp)) != NULL)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
            empty = 0;
            break;
        }
    closedir(dp);
    if (!empty)
        return owt_diag_set(
            d, -ENOTEMPTY, dir, 0,
            "the output directory exists and is not empty (use --force to write into it)");
    return 0;
}
