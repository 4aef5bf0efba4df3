/* app_struct.h: option parsing and set-up shared by `owt-hil sim` and `owt-hil modal`. */
#ifndef OWT_APP_STRUCT_H
#define OWT_APP_STRUCT_H

#include "owt/simulator.h"

struct owt_cfg;

#define APP_STRUCT_MAX_SETS 64

struct app_struct_args {
    const char *config; /* NULL: $OWT_CONFIG, ./config/default.yaml, <exe>/../config */
    const char *sets[APP_STRUCT_MAX_SETS];
    int n_sets;
    struct owt_sim_opts opts;
    double duration_s; /* <= 0: config */
    const char *out_dir;
    int force; /* --force: replace existing outputs */
};

/* Bounds of the numeric options, those of the configuration keys they override. */
#define APP_MAX_DURATION_S 1e7
#define APP_MIN_DT_S 1e-5
#define APP_MAX_DT_S 10.0
/* At most this many steps are kept in memory by `sim` (5 series of 8 bytes: 400 MB). */
#define APP_MAX_STEPS 10000000.0

/* Parse s as a finite number in [lo, hi] into *v. Returns 0, or -1 after printing
 * "PROG: OPT: 'S' is not a (finite) number" or "PROG: OPT S is outside [lo, hi] UNIT". */
int app_parse_num(const char *prog, const char *opt, const char *s, double lo, double hi,
                  const char *unit, double *v);

/* The configuration used without --config: $OWT_CONFIG, else config/default.yaml when it is
 * readable here, else the one beside the executable (EXE_DIR/../config/default.yaml, written
 * into buf), else config/default.yaml. */
const char *app_default_config(char *buf, size_t size);
void app_struct_args_init(struct app_struct_args *a);
/* Consume a common option (--config, --set, --duration, --dt, --integrator, --soil-damping,
 * --fixed-base, --out, --force) at argv[*i] (advancing *i past its value). Returns 1 when
 * consumed, 0 when not a common option, -1 on a usage error (message printed). */
int app_struct_parse_common(struct app_struct_args *a, int argc, char **argv, int *i);
/* Resolve and load the configuration (the path the user gave is the one named in an error)
 * and apply --set. Prints the error and returns 2 on failure. */
int app_struct_load(struct app_struct_args *a, const char *cmd, struct owt_cfg **cfg);
/* Build the simulator from a loaded configuration and reject unused keys (frees *cfg on
 * failure). Same returns as app_struct_open(). */
int app_struct_build(struct app_struct_args *a, const char *cmd, struct owt_cfg **cfg,
                     struct owt_sim **sim);
/* app_struct_load() then app_struct_build(). Prints "file:line: reason" and returns 2 on
 * bad input, 1 on other failures. */
int app_struct_open(struct app_struct_args *a, const char *cmd, struct owt_cfg **cfg,
                    struct owt_sim **sim);
/* The commands a loaded turbine configuration makes inert (owt-hil run, resim):
 * *damper_off: turbine.damper.enabled false; *torque_off: simulation.rotor_speed_dof false.
 * Returns the status bits of owt/emu.h (OWT_EMU_F_DAMPER_INERT, OWT_EMU_F_TORQUE_INERT). */
unsigned app_inert_bits(const struct owt_cfg *cfg, int *damper_off, int *torque_off);

#endif
