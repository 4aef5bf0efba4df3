/* expr.h: the expression language of test procedures (docs/testing-firmware.md).
 *
 * An expression is parsed once (owt_expr_parse: allocates) into a small tree whose names are
 * resolved to slots of a value vector by the caller's resolver (decoded bus signals by DBC
 * name, plant outputs by quantity name, all in SI units). owt_expr_eval() is then called once
 * per step, in step order, with the step's values: it allocates nothing and updates the
 * state of the window aggregates.
 *
 * Grammar (lowest precedence first):
 *   expr    := and { ("||" | "or") and }
 *   and     := not { ("&&" | "and") not }
 *   not     := ("!" | "not") not | cmp
 *   cmp     := sum [ ("<" | "<=" | ">" | ">=" | "==" | "!=") sum ]
 *   sum     := prod { ("+" | "-") prod }
 *   prod    := unary { ("*" | "/") unary }
 *   unary   := "-" unary | primary
 *   primary := NUMBER [UNIT] | NAME | NAME "(" expr [ "," expr ] ")" | "(" expr ")"
 *   (after "NAME OP", a LABEL of NAME's value table: owt_expr_parse_labels)
 * Functions: abs(x); min, max, mean, std, rms (x) over every step since the last
 * owt_expr_reset(), or (x, T) over the last T seconds (a sliding window of ceil(T/dt) steps);
 * rate(x) = (x - x one step before) / dt, rate(x, T) = (x - x T seconds before) / T.
 * Units on literals (deg, deg/s, rad, rad/s, rpm, s, ms, m, mm, m/s, m/s^2, N, kN, MN, N*m,
 * kN*m, MN*m, W, kW, MW, %) are converted to SI. A comparison is 1 or 0; "and"/"or" take
 * non-zero as true. A NaN operand makes a comparison false. */
#ifndef OWT_EXPR_H
#define OWT_EXPR_H

#include <stddef.h>

#include "owt/err.h"

/* Resolve a name (name[0..len), not NUL-terminated) to a slot: 0 and *slot, or
 * OWT_E_NOTFOUND. */
typedef int (*owt_expr_resolve_fn)(void *ctx, const char *name, size_t len, size_t *slot);

struct owt_expr;

/* Parse text. file/line/col0 say where the text starts in its file (for the message: the
 * error's column, d->column, is col0 + the offset in text; d->line = line). dt_s > 0 is
 * the step of the evaluation. OWT_E_PARSE (syntax, unknown unit or function, bad window) or
 * OWT_E_NOTFOUND (unknown name); *out NULL then. */
int owt_expr_parse(const char *text, const char *file, int line, int col0, double dt_s,
                   owt_expr_resolve_fn resolve, void *ctx, struct owt_expr **out,
                   struct owt_diag *d);
/* Enumeration labels (a DBC's VAL_ tables): in a comparison "NAME OP LABEL" whose left side
 * is a bare name (resolved to slot) and whose right side is a bare name the resolver does
 * not know, label(ctx, slot, text, len, &value) gives the label's value in slot's units:
 * 0, or OWT_E_NOTFOUND (an error naming the label's column). */
typedef int (*owt_expr_label_fn)(void *ctx, size_t slot, const char *label, size_t len,
                                 double *value);
/* owt_expr_parse() with labels (label may be NULL: none). */
int owt_expr_parse_labels(const char *text, const char *file, int line, int col0, double dt_s,
                          owt_expr_resolve_fn resolve, owt_expr_label_fn label, void *ctx,
                          struct owt_expr **out, struct owt_diag *d);
void owt_expr_free(struct owt_expr **e); /* NULL-safe, clears *e */

/* Forget the aggregate and rate state (a new window starts at the next evaluation). */
void owt_expr_reset(struct owt_expr *e);
/* One step: *value = the expression over slots (values indexed by slot). RT-safe. */
void owt_expr_eval(struct owt_expr *e, const double *slots, double *value);

/* The deciding value of the last evaluation: the left operand's value when the expression
 * is a comparison, else the expression's value. */
double owt_expr_lhs(const struct owt_expr *e);
/* The right operand's value of the last evaluation when the expression is a comparison
 * (the threshold of a plot), else NaN. */
double owt_expr_rhs(const struct owt_expr *e);

/* A unit's factor to SI ("deg/s" -> pi/180): 0 and *k, or OWT_E_NOTFOUND. */
int owt_expr_unit(const char *unit, size_t len, double *k);

#endif
