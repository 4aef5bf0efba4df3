/* bench_step.c: cost of one simulator step (owt/simulator.h) on one core.
 *
 *   owt-bench-step -c CONFIG [--set PATH=VALUE]... [--integrator NAME] [--fixed-base 0|1]
 *                  [--dt S] [-n STEPS] [-w WARMUP] [--label NAME] [--samples 0|1]
 *
 * Loads the configuration (the same document owt-hil run reads), applies the overrides,
 * creates the simulator (timed: start-up), runs WARMUP untimed steps, then STEPS steps, each
 * timed with CLOCK_MONOTONIC into a preallocated array (sorted afterwards: exact median,
 * p99, max). Real-time factor = simulated seconds / wall seconds over the timed steps.
 * With -n 0 it stops after start-up and the warm-up: tools/bench runs it under callgrind
 * twice (-n N and -n 0, the same -w) and divides the difference by N for instructions per
 * step. sched= says the policy it ran under (tools/bench starts it with chrt -f and taskset
 * where that is permitted, so a p99 is not the other processes' preemption).
 *
 * Prints one line:
 *   bench step label=.. integrator=.. dt_s=.. steps=N sim_s=.. wall_s=.. rtf=..
 *         step_median_us=.. step_p99_us=.. step_max_us=.. step_mean_us=.. init_s=..
 *         maxrss_kB=.. hub_wind_mps=.. thrust_kN=.. nacelle_disp_fa_m=.. cpu_s=.. cpu_rtf=..
 *         sched=fifo|rr|other cpus=N
 * (hub_wind_mps, thrust_kN, nacelle_disp_fa_m are the final outputs: a sanity check that the case is the one asked for).
 * Exit 0, 1 on a simulator error, 2 on bad arguments or configuration. */
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_sim.h"
#include "bench_util.h"
#include "owt/cfg.h"
#include "owt/err.h"
#include "owt/sim.h"
#include "owt/simulator.h"

#define MAX_SETS 32

static void usage(void)
{
    fprintf(stderr, "usage: owt-bench-step -c CONFIG [--set PATH=VALUE]... [--integrator NAME]\n"
                    "                      [--fixed-base 0|1] [--dt S] [-n STEPS] [-w WARMUP] "
                    "[--label NAME]\n"
                    "                      [--damper-loop GAIN_Nspm]\n");
}

struct args {
    const char *cfg_path, *label;
    const char *sets[MAX_SETS];
    size_t n_sets;
    long steps, warmup;
    double damper_gain_Nspm; /* > 0: a closed loop, damper force -G v_nacelle each step */
    struct owt_sim_opts so;
};

/* the command line into *o: -1 to go on, else the exit status */
static int parse_args(int argc, char **argv, struct args *o)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage();
            return 0;
        }
        const char *v = i + 1 < argc ? argv[++i] : NULL;
        if (!v) {
            usage();
            return 2;
        }
        if (!strcmp(a, "-c"))
            o->cfg_path = v;
        else if (!strcmp(a, "--set")) {
            if (o->n_sets == MAX_SETS) {
                fprintf(stderr, "owt-bench-step: at most %d --set\n", MAX_SETS);
                return 2;
            }
            o->sets[o->n_sets++] = v;
        } else if (!strcmp(a, "--integrator"))
            o->so.integrator = v;
        else if (!strcmp(a, "--fixed-base"))
            o->so.fixed_base = atoi(v) != 0;
        else if (!strcmp(a, "--dt")) {
            o->so.dt_s = strtod(v, NULL);
            if (!(o->so.dt_s > 0.0)) {
                fprintf(stderr, "owt-bench-step: bad --dt '%s'\n", v);
                return 2;
            }
        } else if (!strcmp(a, "-n")) {
            if (bench_parse_count(v, "step count", &o->steps))
                return 2;
        } else if (!strcmp(a, "-w")) {
            if (bench_parse_count(v, "warm-up count", &o->warmup))
                return 2;
        } else if (!strcmp(a, "--label"))
            o->label = v;
        else if (!strcmp(a, "--damper-loop")) {
            o->damper_gain_Nspm = strtod(v, NULL);
            if (!(o->damper_gain_Nspm >= 0.0)) {
                fprintf(stderr, "owt-bench-step: bad --damper-loop '%s'\n", v);
                return 2;
            }
        } else {
            usage();
            return 2;
        }
    }
    return -1;
}

/* The scheduling policy this process runs under. */
static const char *sched_name(void)
{
    int p = sched_getscheduler(0);
    return p == SCHED_FIFO ? "fifo" : p == SCHED_RR ? "rr" : p < 0 ? "?" : "other";
}

int main(int argc, char **argv)
{
    static struct args A;
    A.label = "step";
    A.steps = 1000;
    A.warmup = 10;
    owt_sim_opts_default(&A.so);
    const int prc = parse_args(argc, argv, &A);
    if (prc >= 0)
        return prc;
    const char *cfg_path = A.cfg_path, *label = A.label;
    const char *const *sets = A.sets;
    const size_t n_sets = A.n_sets;
    const long steps = A.steps, warmup = A.warmup;
    const double damper_gain_Nspm = A.damper_gain_Nspm;
    struct owt_sim_opts so = A.so;
    if (!cfg_path) {
        usage();
        return 2;
    }
    struct owt_cfg *cfg = NULL;
    struct owt_sim *sim = NULL;
    int64_t init_ns = 0;
    int rc = bench_sim_open("owt-bench-step", cfg_path, sets, n_sets, &so, &cfg, &sim, &init_ns);
    if (rc) {
        owt_sim_free(&sim);
        owt_cfg_free(&cfg);
        return 2;
    }
    int64_t *dt_ns = malloc((size_t)(steps > 0 ? steps : 1) * sizeof *dt_ns);
    if (!dt_ns) {
        fprintf(stderr, "owt-bench-step: out of memory\n");
        return 1;
    }
    struct owt_sim_out out;
    memset(&out, 0, sizeof out);
    /* --damper-loop: the command of a controller between two steps (velocity feedback on the
     * damper's actuator), so the inputs change between the outputs and the next step */
    struct owt_sim_cmd cmd;
    memset(&cmd, 0, sizeof cmd);
    const struct owt_sim_cmd *cp = damper_gain_Nspm > 0.0 ? &cmd : NULL;
    cmd.flags = OWT_CMD_DAMPER;
    rc = 0;
    /* The warm-up runs with -n 0 too, so that callgrind's (run - start-up) difference counts
     * the timed steps only (the first call after a reset solves every element). */
    for (long k = 0; k < warmup && rc == 0; k++) {
        cmd.damper_force_N[0] = -damper_gain_Nspm * out.nacelle_vel_fa_mps;
        cmd.damper_force_N[1] = -damper_gain_Nspm * out.nacelle_vel_ss_mps;
        rc = owt_sim_step(sim, cp, &out);
    }
    if (rc) {
        fprintf(stderr, "owt-bench-step: warm-up step failed at t = %.4f s: %s\n",
                owt_sim_time_s(sim), owt_strerror(rc));
    } else if (steps > 0) {
        struct timespec c0, c1;
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
        int64_t t0 = bench_now_ns();
        for (long k = 0; k < steps && rc == 0; k++) {
            cmd.damper_force_N[0] = -damper_gain_Nspm * out.nacelle_vel_fa_mps;
            cmd.damper_force_N[1] = -damper_gain_Nspm * out.nacelle_vel_ss_mps;
            int64_t a = bench_now_ns();
            rc = bench_timed_step(sim, cp, &out);
            dt_ns[k] = bench_now_ns() - a;
        }
        int64_t t1 = bench_now_ns();
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
        const double cpu_s =
            (double)(c1.tv_sec - c0.tv_sec) + 1e-9 * (double)(c1.tv_nsec - c0.tv_nsec);
        if (rc) {
            fprintf(stderr, "owt-bench-step: step failed at t = %.4f s: %s\n", owt_sim_time_s(sim),
                    owt_strerror(rc));
        } else {
            struct bench_quant q;
            bench_quantiles(dt_ns, (size_t)steps, &q);
            double wall_s = (double)(t1 - t0) * 1e-9;
            double sim_s = (double)steps * owt_sim_dt_s(sim);
            printf("bench step label=%s integrator=%s dt_s=%g steps=%ld sim_s=%.3f wall_s=%.4f "
                   "rtf=%.1f step_median_us=%.2f step_p99_us=%.2f step_max_us=%.2f "
                   "step_mean_us=%.2f init_s=%.3f maxrss_kB=%ld hub_wind_mps=%.3f thrust_kN=%.1f "
                   "nacelle_disp_fa_m=%.4f cpu_s=%.4f cpu_rtf=%.1f sched=%s\n",
                   label, owt_sim_integrator_name(sim), owt_sim_dt_s(sim), steps, sim_s, wall_s,
                   sim_s / wall_s, q.median_us, q.p99_us, q.max_us, q.mean_us,
                   (double)init_ns * 1e-9, bench_maxrss_kB(), out.hub_wind_mps,
                   out.rotor_thrust_N * 1e-3, out.nacelle_disp_fa_m, cpu_s, sim_s / cpu_s,
                   sched_name());
        }
    } else {
        printf("bench step label=%s integrator=%s dt_s=%g steps=0 init_s=%.3f maxrss_kB=%ld\n",
               label, owt_sim_integrator_name(sim), owt_sim_dt_s(sim), (double)init_ns * 1e-9,
               bench_maxrss_kB());
    }
    free(dt_ns);
    owt_sim_free(&sim);
    owt_cfg_free(&cfg);
    return rc ? 1 : 0;
}
