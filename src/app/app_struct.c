/* app_struct.c: shared option parsing and set-up of `owt-hil sim` and `owt-hil modal`. */
#include "app_struct.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "owt/cfg.h"
#include "owt/emu.h"
#include "owt/err.h"
#include "owt/paths.h"

void app_struct_args_init(struct app_struct_args *a)
{
    memset(a, 0, sizeof *a);
    owt_sim_opts_default(&a->opts);
}

static int need_value(int argc, char **argv, int i)
{
    /* "--out" after "--duration" is the next option, not a missing value's stand-in */
    if (i + 1 >= argc || (argv[i + 1][0] == '-' && argv[i + 1][1] == '-' && argv[i + 1][2])) {
        fprintf(stderr, "owt-hil: option %s needs a value\n", argv[i]);
        return -1;
    }
    return 0;
}

/* A finite number in [lo, hi]; the message names the option and the range. */
int app_parse_num(const char *prog, const char *opt, const char *s, double lo, double hi,
                  const char *unit, double *v)
{
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end) {
        fprintf(stderr, "%s: %s: '%.40s' is not a number\n", prog, opt, s);
        return -1;
    }
    if (!isfinite(x) || errno == ERANGE) {
        fprintf(stderr, "%s: %s: '%.40s' is not a finite number\n", prog, opt, s);
        return -1;
    }
    if (!(x >= lo && x <= hi)) {
        fprintf(stderr, "%s: %s %.40s is outside [%g, %g]%s%s\n", prog, opt, s, lo, hi,
                unit ? " " : "", unit ? unit : "");
        return -1;
    }
    *v = x;
    return 0;
}

int app_struct_parse_common(struct app_struct_args *a, int argc, char **argv, int *i)
{
    const char *o = argv[*i];
    if (!strcmp(o, "--fixed-base")) {
        a->opts.fixed_base = 1;
        return 1;
    }
    if (!strcmp(o, "--force")) {
        a->force = 1;
        return 1;
    }
    if (strcmp(o, "--config") && strcmp(o, "--soil-damping") && strcmp(o, "--integrator") &&
        strcmp(o, "--set") && strcmp(o, "--duration") && strcmp(o, "--out") && strcmp(o, "--dt"))
        return 0;
    if (need_value(argc, argv, *i))
        return -1;
    const char *v = argv[++*i];
    if (!*v) {
        fprintf(stderr, "owt-hil: option %s needs a value (got an empty one)\n", o);
        return -1;
    }
    double x;
    if (!strcmp(o, "--config"))
        a->config = v;
    else if (!strcmp(o, "--integrator"))
        a->opts.integrator = v;
    else if (!strcmp(o, "--out"))
        a->out_dir = v;
    else if (!strcmp(o, "--set")) {
        if (a->n_sets >= APP_STRUCT_MAX_SETS) {
            fprintf(stderr, "owt-hil: too many --set (at most %d)\n", APP_STRUCT_MAX_SETS);
            return -1;
        }
        a->sets[a->n_sets++] = v;
    } else if (!strcmp(o, "--soil-damping")) {
        if (app_parse_num("owt-hil", o, v, 0, 1, "(a ratio)", &x))
            return -1;
        a->opts.soil_damping_ratio = x;
    } else if (!strcmp(o, "--duration")) {
        /* the configuration's bound (simulation.duration_s) */
        if (app_parse_num("owt-hil", o, v, 1e-6, APP_MAX_DURATION_S, "s", &x))
            return -1;
        a->duration_s = x;
    } else {
        /* the configuration's bounds of simulation.dt_s */
        if (app_parse_num("owt-hil", o, v, APP_MIN_DT_S, APP_MAX_DT_S, "s", &x))
            return -1;
        a->opts.dt_s = x;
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

int app_struct_load(struct app_struct_args *a, const char *cmd, struct owt_cfg **cfg)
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
    return 0;
}

int app_struct_build(struct app_struct_args *a, const char *cmd, struct owt_cfg **cfg,
                     struct owt_sim **sim)
{
    char msg[1200];
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_sim_create(owt_cfg_root(*cfg), &a->opts, sim, &d);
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

int app_struct_open(struct app_struct_args *a, const char *cmd, struct owt_cfg **cfg,
                    struct owt_sim **sim)
{
    int rc = app_struct_load(a, cmd, cfg);
    return rc ? rc : app_struct_build(a, cmd, cfg, sim);
}

unsigned app_inert_bits(const struct owt_cfg *cfg, int *damper_off, int *torque_off)
{
    const struct owt_cfg_node *tr = owt_cfg_root(cfg);
    const struct owt_cfg_node *dn = owt_cfg_child(owt_cfg_child(tr, "turbine"), "damper");
    const struct owt_cfg_node *sn = owt_cfg_child(tr, "simulation");
    int damper = 0, rdof = 0;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    if (!dn || owt_cfg_get_bool(dn, "enabled", OWT_CFG_OPTIONAL, 0, &damper, &d) < 0)
        damper = 0;
    if (!sn || owt_cfg_get_bool(sn, "rotor_speed_dof", OWT_CFG_OPTIONAL, 0, &rdof, &d) < 0)
        rdof = 0;
    *damper_off = !damper;
    *torque_off = !rdof;
    return (damper ? 0u : OWT_EMU_F_DAMPER_INERT) | (rdof ? 0u : OWT_EMU_F_TORQUE_INERT);
}
