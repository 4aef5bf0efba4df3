/* err.c: text of error codes and the diagnostic record shared by all parsers. */
#include "owt/err.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const char *const err_text[] = {
#define OWT_ERR_TEXT_(name, text) text,
    OWT_ERR_LIST(OWT_ERR_TEXT_)
#undef OWT_ERR_TEXT_
};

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
