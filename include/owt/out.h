/* out.h: output files and directories that never follow a symbolic link and never replace an
 * existing file unless asked to (OWT_OUT_FORCE, the programs' --force).
 *
 * A file is written to a temporary PATH.part created with O_CREAT|O_EXCL|O_NOFOLLOW in the
 * target's directory and moved onto PATH by owt_out_commit() (without --force by link(), so
 * a file that appeared meanwhile is not replaced either); a reader never sees a half-written
 * PATH, and an aborted write leaves nothing. OWT_OUT_DIRECT writes PATH itself (a log that
 * must survive a crash), created O_EXCL|O_NOFOLLOW. A symbolic link at PATH is an existing
 * file: --force replaces the link, never its target. An existing character device or FIFO
 * (/dev/null) is written as it is.
 *
 * Not RT-safe (stdio, file-system calls): open at start-up, commit at the end. */
#ifndef OWT_OUT_H
#define OWT_OUT_H

#include <stdio.h>

#include "owt/err.h"

#define OWT_OUT_FORCE 1u  /* replace an existing file; accept a non-empty directory */
#define OWT_OUT_DIRECT 2u /* write PATH itself, no temporary */

#define OWT_OUT_PATH_MAX 4096

struct owt_out {
    FILE *f; /* write through this; NULL when not open */
    unsigned flags;
    int special; /* an existing device or FIFO, written in place */
    char path[OWT_OUT_PATH_MAX];
    char tmp[OWT_OUT_PATH_MAX + 8];
};

/* Open o for writing path (see above). Errors (d names the path): -EEXIST (exists, no
 * FORCE; or PATH.part exists), -EISDIR, -ENAMETOOLONG, or the open's -errno. */
int owt_out_open(struct owt_out *o, const char *path, unsigned flags, struct owt_diag *d);
/* Flush, close and move the temporary onto the target. On failure the temporary is removed
 * and the target is untouched. */
int owt_out_commit(struct owt_out *o, struct owt_diag *d);
/* Close and remove the temporary (DIRECT: keep what was written). NULL-safe, idempotent. */
void owt_out_abort(struct owt_out *o);

/* Fail early, before any work: 0 when path could be written with these flags, else the
 * error owt_out_open() would give. Creates nothing. */
int owt_out_check(const char *path, unsigned flags, struct owt_diag *d);

/* An output directory: created when absent (mode 0777 & umask). An existing one must be a
 * directory, not a symbolic link, and empty unless FORCE (-ENOTEMPTY). */
int owt_out_dir(const char *dir, unsigned flags, struct owt_diag *d);

#endif
