/* file.h: a whole input file read into memory (the DBC reader, the fuzz corpus replay). */
#ifndef OWT_FILE_H
#define OWT_FILE_H

#include <stddef.h>

/* Read the file at path into a new buffer (*text, freed by the caller, NUL-terminated one
 * byte past *len; contents may hold NUL bytes) and return 0. Fails with -errno when it
 * cannot be opened, -EISDIR for a directory, -EFBIG when it holds more than max_B bytes,
 * -EIO on a read error, OWT_E_NOMEM; *text is NULL then. */
int owt_file_read(const char *path, size_t max_B, char **text, size_t *len);

#endif
