/* ecu_args.c: the option parser of owt-ctl and owt-discon (ecu_args.h). */
#include "ecu_args.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const struct ecu_opt *find(const struct ecu_parser *p, const char *name)
{
    for (size_t k = 0; k < p->n_opts; k++)
        if (!strcmp(p->opts[k].name, name))
            return &p->opts[k];
    return NULL;
}

/* 0, or 2 after the message */
static int take(const struct ecu_parser *p, const struct ecu_opt *o, const char *v, char *args)
{
    char *end;
    errno = 0;
    if (o->kind == ECU_STR) {
        memcpy(args + o->off, &v, sizeof v);
    } else if (o->kind == ECU_NUM) {
        double x = strtod(v, &end);
        if (errno || *end || end == v || (!o->inf_ok && !isfinite(x)) ||
            !(o->lo_open ? x > o->lo : x >= o->lo) || !(x <= o->hi)) {
            if (o->wants)
                fprintf(stderr, "%s: %s wants %s, not '%s'\n", p->prog, o->name, o->wants, v);
            else
                fprintf(stderr, "%s: %s wants a number in [%g, %g], not '%s'\n", p->prog, o->name,
                        o->lo, o->hi, v);
            return 2;
        }
        memcpy(args + o->off, &x, sizeof x);
    } else {
        unsigned long long x = strtoull(v, &end, 10);
        if (errno || *end || end == v || v[0] == '-') {
            fprintf(stderr, "%s: %s wants a count, not '%s'\n", p->prog, o->name, v);
            return 2;
        }
        memcpy(args + o->off, &x, sizeof x);
    }
    return 0;
}

int ecu_args_parse(const struct ecu_parser *p, int argc, char **argv, void *args)
{
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(o, "--version") || !strcmp(o, "-V")) {
            printf("%s %s\n", p->prog, OWT_VERSION);
            exit(0);
        }
        if (!strcmp(o, "-h") || !strcmp(o, "--help"))
            return 1;
        const struct ecu_opt *opt = find(p, o);
        if (opt && opt->kind == ECU_FLAG) {
            memcpy((char *)args + opt->off, &opt->flag_value, sizeof opt->flag_value);
            continue;
        }
        if (!v) {
            fprintf(stderr, "%s: %s needs a value (or is unknown)\n", p->prog, o);
            return 2;
        }
        i++;
        int rc = opt ? take(p, opt, v, args) : p->hook ? p->hook(args, o, v) : -1;
        if (rc < 0) {
            fprintf(stderr, "%s: unknown option '%s'\n", p->prog, o);
            return 2;
        }
        if (rc)
            return rc;
    }
    return 0;
}

double ecu_backoff_next(double wait_s, double retry_s)
{
    double cap_s = retry_s > ECU_BACKOFF_MAX_S ? retry_s : ECU_BACKOFF_MAX_S;
    double next_s = 2 * wait_s;
    return next_s < cap_s ? next_s : cap_s;
}
