/* app_struct.c: shared option parsing and set-up of `owt-hil sim` and `owt-hil modal`. */
#include "app_struct.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "owt/cfg.h"
#include "owt/err.h"
#include "owt/paths.h"

void app_struct_args_init(struct app_struct_args *a)
{
    memset(a, 0, sizeof *a);
    owt_sim_opts_default(&a->opts);
}

static int need_value(int argc, char **argv, int i)
{
    if (i + 1 >= argc) {
        fprintf(stderr, "owt-hil: option %s needs a value\n", argv[i]);
        return -1;
    }
    return 0;
}

static int parse_num(const char *opt, const char *s, double *v)
{
    char *end;
    *v = strtod(s, &end);
    if (end == s || *end) {
        fprintf(stderr, "owt-hil: %s: '%s' is not a number\n", opt, s);
        return -1;
    }
    return 0;
}

int app_struct_parse_common(struct app_struct_args *a, int argc, char **argv, int *i)
{
    const char *o = argv[*i];
    if (!strcmp(o, "--fixed-base")) {
        a->opts.fixed_base = 1;
        return 1;
    }
    if (strcmp(o, "--config") && strcmp(o, "--soil-damping") && strcmp(o, "--integrator") &&
        strcmp(o, "--set") && strcmp(o, "--duration") && strcmp(o, "--out") && strcmp(o, "--dt"))
        return 0;
    if (need_value(argc, argv, *i))
        return -1;
    const char *v = argv[++*i];
    double x;
    if (!strcmp(o, "--config"))
        a->config = v;
    else if (!strcmp(o, "--integrator"))
        a->opts.integrator = v;
    else if (!strcmp(o, "--out"))
        a->out_dir = v;
    else if (!strcmp(o, "--set")) {
        if (a->n_sets >= APP_STRUCT_MAX_SETS) {
            fprintf(stderr, "owt-hil: too many --set\n");
            return -1;
        }
        a->sets[a->n_sets++] = v;
    } else {
        if (parse_num(o, v, &x))
            return -1;
        if (!strcmp(o, "--soil-damping")) {
            if (x < 0 || x > 1) {
                fprintf(stderr, "owt-hil: --soil-damping must be a ratio in [0, 1]\n");
                return -1;
            }
            a->opts.soil_damping_ratio = x;
        } else if (!strcmp(o, "--duration")) {
            if (!(x > 0)) {
                fprintf(stderr, "owt-hil: --duration must be > 0\n");
                return -1;
            }
            a->duration_s = x;
        } else {
            if (!(x > 0)) {
                fprintf(stderr, "owt-hil: --dt must be > 0\n");
                return -1;
            }
            a->opts.dt_s = x;
        }
    }
    return 1;
}

const char *app_default_config(char *buf, size_t size)
{
    const char *env = getenv("OWT_CONFIG");
    if (env && *env)
        return env;
    owt_data_find("config/default.yaml", buf, size); /* on failure buf names what was sought */
    return buf;
}

int app_struct_open(struct app_struct_args *a, const char *cmd, struct owt_cfg **cfg,
                    struct owt_sim **sim)
{
    char buf[PATH_MAX + 32], msg[1200];
    const char *path = a->config ? a->config : app_default_config(buf, sizeof buf);
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_cfg_load(path, cfg, &d);
    if (rc) {
        fprintf(stderr, "owt-hil %s: %s\n", cmd, owt_diag_format(&d, msg, sizeof msg));
        return 2;
    }
    for (int k = 0; k < a->n_sets; k++)
        if ((rc = owt_cfg_set(*cfg, a->sets[k], &d))) {
            fprintf(stderr, "owt-hil %s: %s\n", cmd, owt_diag_format(&d, msg, sizeof msg));
            owt_cfg_free(cfg);
            return 2;
        }
    rc = owt_sim_create(owt_cfg_root(*cfg), &a->opts, sim, &d);
    if (!rc)
        rc = owt_cfg_check_unused(*cfg, &d);
    if (rc) {
        int bad_input = rc == OWT_E_CONFIG || rc == OWT_E_UNIT || rc == OWT_E_PARSE ||
                        rc == OWT_E_RANGE || rc == OWT_E_NOTFOUND || rc < 0;
        fprintf(stderr, "owt-hil %s: %s\n", cmd, owt_diag_format(&d, msg, sizeof msg));
        owt_sim_free(sim);
        owt_cfg_free(cfg);
        return bad_input ? 2 : 1;
    }
    return 0;
}
