/* bench_sim.h: the simulator set-up the simulator benchmarks share (owt-bench-step,
 * owt-bench-rt): the configuration, its --set overrides, owt_sim_create, each failure printed
 * as "PROG: WHAT: error: detail". Header-only: owt-bench-pingpong links no simulator. */
#ifndef OWT_BENCH_SIM_H
#define OWT_BENCH_SIM_H

#include <stdint.h>
#include <stdio.h>

#include "bench_util.h"
#include "owt/cfg.h"
#include "owt/err.h"
#include "owt/simulator.h"

static inline void bench_print_diag(const char *prog, const char *what, int rc,
                                    const struct owt_diag *d)
{
    char buf[1200];
    fprintf(stderr, "%s: %s: %s: %s\n", prog, what, owt_strerror(rc),
            owt_diag_format(d, buf, sizeof buf));
}

/* Loads cfg_path, applies the n_sets overrides and creates the simulator with so. 0, or the
 * error code after printing it (the caller frees *cfg and *sim either way). *create_ns (may be
 * NULL) gets the wall time of owt_sim_create. */
static inline int bench_sim_open(const char *prog, const char *cfg_path, const char *const *sets,
                                 size_t n_sets, const struct owt_sim_opts *so, struct owt_cfg **cfg,
                                 struct owt_sim **sim, int64_t *create_ns)
{
    struct owt_diag d = {0};
    int rc = owt_cfg_load(cfg_path, cfg, &d);
    if (rc) {
        bench_print_diag(prog, "configuration", rc, &d);
        return rc;
    }
    for (size_t k = 0; k < n_sets; k++)
        if ((rc = owt_cfg_set(*cfg, sets[k], &d))) {
            bench_print_diag(prog, sets[k], rc, &d);
            return rc;
        }
    int64_t t0 = bench_now_ns();
    rc = owt_sim_create(owt_cfg_root(*cfg), so, sim, &d);
    if (create_ns)
        *create_ns = bench_now_ns() - t0;
    if (rc)
        bench_print_diag(prog, "simulator", rc, &d);
    return rc;
}

/* owt_sim_step behind a call the compiler cannot inline (bench_timed.c): the function
 * tools/bench names to callgrind's --toggle-collect for the profile of the timed steps. */
int bench_timed_step(struct owt_sim *sim, const struct owt_sim_cmd *cmd, struct owt_sim_out *out);

#endif
