/* err.c: text of error codes and the diagnostic record shared by all parsers. */
#include "owt/err.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const char *const err_text[] = {
#define OWT_ERR_TEXT_(name, text) text,
    OWT_ERR_LIST(OWT_ERR_TEXT_)
#undef OWT_ERR_TEXT_
};

static const char *const err_name[] = {
#define OWT_ERR_NAME_(name, text) #name,
    OWT_ERR_LIST(OWT_ERR_NAME_)
#undef OWT_ERR_NAME_
};

/* the errno values the library returns, by name */
#define E_(x)                                                                                      \
    {                                                                                              \
        x, #x                                                                                      \
    }
static const struct {
    int code;
    const char *name;
} errno_name[] = {
    E_(EPERM),   E_(ENOENT),        E_(EINTR),    E_(EIO),       E_(ENXIO),    E_(E2BIG),
    E_(EBADF),   E_(EAGAIN),        E_(ENOMEM),   E_(EACCES),    E_(EFAULT),   E_(EBUSY),
    E_(EEXIST),  E_(ENODEV),        E_(ENOTDIR),  E_(EISDIR),    E_(EINVAL),   E_(ENFILE),
    E_(EMFILE),  E_(EFBIG),         E_(ENOSPC),   E_(EPIPE),     E_(ERANGE),   E_(ENAMETOOLONG),
    E_(ELOOP),   E_(ENOBUFS),       E_(ENETDOWN), E_(ETIMEDOUT), E_(EMSGSIZE), E_(EOVERFLOW),
    E_(ENOTSUP), E_(EADDRNOTAVAIL),
};
#undef E_

const char *owt_err_name(int code)
{
    if (code == 0)
        return "OK";
    if (code <= -4096 && code > -4096 - OWT_E_COUNT_)
        return err_name[-4096 - code];
    for (size_t i = 0; i < sizeof errno_name / sizeof errno_name[0]; i++)
        if (errno_name[i].code == -code)
            return errno_name[i].name;
    return "?";
}

const char *owt_strerror(int code)
{
    if (code == 0)
        return "success";
    if (code <= -4096 && code > -4096 - OWT_E_COUNT_)
        return err_text[-4096 - code];
    if (code < 0 && code > -4096)
        return strerror(-code);
    return "unknown error";
}

int owt_diag_set(struct owt_diag *d, int code, const char *file, int line, const char *fmt, ...)
{
    if (!d)
        return code;
    snprintf(d->file, sizeof d->file, "%s", file ? file : "<input>");
    d->line = line;
    d->column = 0;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(d->msg, sizeof d->msg, fmt, ap);
    va_end(ap);
    return code;
}

const char *owt_diag_format(const struct owt_diag *d, char *buf, size_t size)
{
    if (!size)
        return buf;
    if (d->line > 0)
        snprintf(buf, size, "%s:%d: %s", d->file, d->line, d->msg);
    else
        snprintf(buf, size, "%s: %s", d->file, d->msg);
    return buf;
}
