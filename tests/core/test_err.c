/* test_err.c: error codes are an enum (a switch on them compiles), each has a distinct value,
 * a text and a symbolic name; errno codes keep the system's text and get their name. */
#include <errno.h>

#include "check.h"
#include "owt/err.h"

static const char *classify(int rc)
{
    switch ((enum owt_err)rc) { /* compiles only because the codes are constants of an enum */
    case OWT_OK:
        return "ok";
    case OWT_E_CONFIG:
    case OWT_E_PARSE:
    case OWT_E_UNIT:
    case OWT_E_RANGE:
        return "bad input";
    default:
        return "other";
    }
}

int main(void)
{
    CHECK_EQ_I64(OWT_E_CONFIG, -4096);
    CHECK_EQ_I64(OWT_E_PARSE, -4097);
    CHECK_STR(classify(0), "ok");
    CHECK_STR(classify(OWT_E_PARSE), "bad input");
    CHECK_STR(classify(OWT_E_CRC), "other");
    CHECK_STR(owt_err_name(0), "OK");
    CHECK_STR(owt_err_name(OWT_E_CONFIG), "OWT_E_CONFIG");
    CHECK_STR(owt_err_name(OWT_E_NOMEM), "OWT_E_NOMEM");
    CHECK_STR(owt_err_name(-ENOENT), "ENOENT");
    CHECK_STR(owt_err_name(-EPERM), "EPERM");
    CHECK_STR(owt_err_name(-4096 - OWT_E_COUNT_), "?");
    CHECK_STR(owt_err_name(12345), "?");
    CHECK_STR(owt_strerror(OWT_E_CRC), "CRC mismatch");
    CHECK_STR(owt_strerror(-ENOENT), strerror(ENOENT));
    /* every project code: distinct, named, with a text */
    for (int i = 0; i < OWT_E_COUNT_; i++) {
        int code = -4096 - i;
        CHECK(strncmp(owt_err_name(code), "OWT_E_", 6) == 0);
        CHECK(strcmp(owt_strerror(code), "unknown error") != 0);
    }
    return CHECK_DONE();
}
