/* err.h: error codes of the owt-hil library and the diagnostic record that parsers fill.
 *
 * Every library call returns int: 0 on success, a negative value on failure. System-call
 * failures are returned as -errno; project codes OWT_E_* count down from -4096 (past the
 * kernel's MAX_ERRNO 4095, so they are never an errno). Library code never prints or exits;
 * programs turn codes into messages with owt_strerror() and into exit status. */
#ifndef OWT_ERR_H
#define OWT_ERR_H

#include <stddef.h>

#define OWT_ERR_LIST(X)                                                                            \
    X(OWT_E_CONFIG, "invalid configuration")                                                       \
    X(OWT_E_PARSE, "malformed input")                                                              \
    X(OWT_E_RANGE, "value out of range")                                                           \
    X(OWT_E_UNIT, "configuration key without a unit suffix")                                       \
    X(OWT_E_NOTFOUND, "no such item")                                                              \
    X(OWT_E_SOLVER, "integrator failed")                                                           \
    X(OWT_E_SOLVER_CONV, "integrator did not converge")                                            \
    X(OWT_E_LINALG, "linear algebra failure (singular or not positive definite)")                  \
    X(OWT_E_BADFRAME, "malformed CAN frame")                                                       \
    X(OWT_E_CRC, "CRC mismatch")                                                                   \
    X(OWT_E_COUNTER, "alive counter error")                                                        \
    X(OWT_E_OVERRUN, "deadline missed")                                                            \
    X(OWT_E_BUSDOWN, "CAN interface missing or down")                                              \
    X(OWT_E_DIVERGE, "re-simulation diverged from the log")                                        \
    X(OWT_E_UNSUPPORTED, "not supported")                                                          \
    X(OWT_E_NOMEM, "out of memory")                                                                \
    X(OWT_E_CONTROLLER, "the controller stopped the run")

/* Codes count down: OWT_E_CONFIG = -4096, OWT_E_PARSE = -4097, ... An enum, so a switch on a
 * return code compiles and the compiler can check it. */
enum owt_err_idx_ {
#define OWT_ERR_IDX_(name, text) name##_IDX_,
    OWT_ERR_LIST(OWT_ERR_IDX_)
#undef OWT_ERR_IDX_
        OWT_E_COUNT_
};
enum owt_err {
    OWT_OK = 0,
#define OWT_ERR_VAL_(name, text) name = -4096 - name##_IDX_,
    OWT_ERR_LIST(OWT_ERR_VAL_)
#undef OWT_ERR_VAL_
};

/* Text for any return code: project codes, -errno, or 0. Never NULL. */
const char *owt_strerror(int code);
/* Symbolic name of a return code: "OWT_E_CONFIG", "ENOENT" (for -ENOENT), "OK" for 0, "?"
 * for anything else. Never NULL. For logs and tests, where the text may change. */
const char *owt_err_name(int code);

/* Where and why an input was rejected: filled by every parser (config, DBC, logs, CSV).
 * file is the path as given, line is 1-based (0 when not applicable). */
struct owt_diag {
    char file[512];
    int line;
    int column;
    char msg[512];
};

/* Fill d (may be NULL) with a printf-style message; returns code, for `return owt_diag_set(...)`. */
int owt_diag_set(struct owt_diag *d, int code, const char *file, int line, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

/* "file:line: msg" into buf (never past size); returns buf. */
const char *owt_diag_format(const struct owt_diag *d, char *buf, size_t size);

#endif
