/* app_struct.h: option parsing and set-up shared by `owt-hil sim` and `owt-hil modal`. */
#ifndef OWT_APP_STRUCT_H
#define OWT_APP_STRUCT_H

#include "owt/simulator.h"

struct owt_cfg;

#define APP_STRUCT_MAX_SETS 64

struct app_struct_args {
    const char *config;          /* NULL: $OWT_CONFIG, ./config/default.yaml, <exe>/../config */
    const char *sets[APP_STRUCT_MAX_SETS];
    int n_sets;
    struct owt_sim_opts opts;
    double duration_s;           /* <= 0: config */
    const char *out_dir;
};

/* The configuration used without --config: $OWT_CONFIG, else config/default.yaml when it is
 * readable here, else the one beside the executable (EXE_DIR/../config/default.yaml, written
 * into buf), else config/default.yaml. */
const char *app_default_config(char *buf, size_t size);
void app_struct_args_init(struct app_struct_args *a);
/* Consume a common option at argv[*i] (advancing *i past its value). Returns 1 when
 * consumed, 0 when not a common option, -1 on a usage error (message printed). */
int app_struct_parse_common(struct app_struct_args *a, int argc, char **argv, int *i);
/* Resolve and load the configuration, apply --set, build the simulator and reject unused
 * keys. Prints "file:line: reason" and returns 2 on bad input, 1 on other failures. */
int app_struct_open(struct app_struct_args *a, const char *cmd, struct owt_cfg **cfg,
                    struct owt_sim **sim);

#endif
