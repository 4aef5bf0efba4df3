/* cmd_sim.c: `owt-hil sim`: run the simulator offline and write DIR/timeseries.csv (every
 * output with its unit) and DIR/summary.json (peak/RMS nacelle displacement, dominant
 * frequency of the fore-aft nacelle displacement, tower-base moment extremes). */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "app_struct.h"
#include "owt/analysis.h"
#include "owt/cfg.h"
#include "owt/model.h"
#include "owt/simulator.h"

const char cmd_sim_summary[] = "run the turbine model offline, write time series and summary";

int cmd_sim(int argc, char **argv);

static void usage(FILE *f)
{
    fprintf(f, "usage: owt-hil sim [--config FILE] [--duration S] [--fixed-base]\n"
               "                   [--soil-damping RATIO] [--integrator NAME] [--dt S]\n"
               "                   [--set key=value]... --out DIR\n"
               "integrators: rk4, arkode-erk (fixed RK4), arkode-dopri (adaptive), cvode-bdf\n");
}

struct col {
    const char *name;
    size_t off;
};

#define C(field, name) {name, offsetof(struct owt_sim_out, field)}
static const struct col cols[] = {
    C(nacelle_disp_fa_m, "nacelle_disp_fa_m"), C(nacelle_disp_ss_m, "nacelle_disp_ss_m"),
    C(nacelle_vel_fa_mps, "nacelle_vel_fa_mps"), C(nacelle_vel_ss_mps, "nacelle_vel_ss_mps"),
    C(nacelle_accel_fa_mps2, "nacelle_accel_fa_mps2"), C(nacelle_accel_ss_mps2, "nacelle_accel_ss_mps2"),
    C(tower_base_moment_fa_Nm, "tower_base_moment_fa_Nm"), C(tower_base_moment_ss_Nm, "tower_base_moment_ss_Nm"),
    C(mudline_moment_fa_Nm, "mudline_moment_fa_Nm"), C(mudline_moment_ss_Nm, "mudline_moment_ss_Nm"),
    C(rotor_speed_radps, "rotor_speed_radps"), C(rotor_azimuth_rad, "rotor_azimuth_rad"),
    C(pitch_rad[0], "pitch1_rad"), C(pitch_rad[1], "pitch2_rad"), C(pitch_rad[2], "pitch3_rad"),
    C(hub_wind_mps, "hub_wind_mps"), C(wave_elev_m, "wave_elev_m"),
    C(damper_stroke_m[0], "damper_stroke_fa_m"), C(damper_stroke_m[1], "damper_stroke_ss_m"),
    C(damper_vel_mps[0], "damper_vel_fa_mps"), C(damper_vel_mps[1], "damper_vel_ss_mps"),
    C(damper_force_N[0], "damper_force_fa_N"), C(damper_force_N[1], "damper_force_ss_N"),
    C(soil_reaction_mudline_N[0], "soil_force_fa_N"), C(soil_reaction_mudline_N[1], "soil_force_ss_N"),
    C(rotor_thrust_N, "rotor_thrust_N"), C(rotor_torque_Nm, "rotor_torque_Nm"),
    C(rotor_power_W, "rotor_power_W"), C(gen_torque_Nm, "gen_torque_Nm"),
};
#undef C

static const char *const q_units[12] = {"m", "m", "m", "m", "m", "m", "m", "m", "m", "m", "rad", "rad"};

static double field(const struct owt_sim_out *o, size_t off)
{
    double v;
    memcpy(&v, (const char *)o + off, sizeof v);
    return v;
}

static void write_row(FILE *f, const struct owt_sim_out *o)
{
    fprintf(f, "%.6f", o->t_s);
    for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++)
        fprintf(f, ",%.9g", field(o, cols[c].off));
    for (int i = 0; i < 12; i++)
        fprintf(f, ",%.9g", o->q[i]);
    for (int i = 0; i < 12; i++)
        fprintf(f, ",%.9g", o->qd[i]);
    fputc('\n', f);
}

static void write_header(FILE *f)
{
    fprintf(f, "t_s");
    for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++)
        fprintf(f, ",%s", cols[c].name);
    for (int i = 0; i < 12; i++)
        fprintf(f, ",q%d_%s", i + 1, q_units[i]);
    for (int i = 0; i < 12; i++)
        fprintf(f, ",qd%d_%sps", i + 1, q_units[i]);
    fputc('\n', f);
}

struct series {
    double *fa, *ss, *mfa, *mss, *mlfa;
    size_t n;
};

static void json_stats(FILE *f, const char *name, const double *x, size_t n, int last)
{
    struct owt_stats st;
    if (owt_stats_compute(x, n, &st)) {
        fprintf(f, "  \"%s\": null%s\n", name, last ? "" : ",");
        return;
    }
    fprintf(f, "  \"%s\": {\"mean\": %.9g, \"rms\": %.9g, \"rms_ac\": %.9g, \"min\": %.9g, "
               "\"max\": %.9g, \"peak_abs\": %.9g}%s\n",
            name, st.mean, st.rms, st.rms_ac, st.min, st.max, st.peak_abs, last ? "" : ",");
}

int cmd_sim(int argc, char **argv)
{
    struct app_struct_args a;
    app_struct_args_init(&a);
    for (int i = 1; i < argc; i++) {
        int used = app_struct_parse_common(&a, argc, argv, &i);
        if (used < 0)
            return 2;
        if (used)
            continue;
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        }
        fprintf(stderr, "owt-hil sim: unknown argument '%s'\n", argv[i]);
        usage(stderr);
        return 2;
    }
    if (!a.out_dir) {
        fprintf(stderr, "owt-hil sim: --out DIR is required\n");
        usage(stderr);
        return 2;
    }
    struct owt_cfg *cfg = NULL;
    struct owt_sim *sim = NULL;
    int rc = app_struct_open(&a, "sim", &cfg, &sim);
    if (rc)
        return rc;
    int status = 1;
    char path[4096], tmp[4200];
    FILE *f = NULL;
    struct series s = {0};
    if (mkdir(a.out_dir, 0777) && errno != EEXIST) {
        fprintf(stderr, "owt-hil sim: cannot create %s: %s\n", a.out_dir, strerror(errno));
        goto out;
    }
    const double dt = owt_sim_dt_s(sim);
    const double dur = a.duration_s > 0 ? a.duration_s : owt_sim_duration_s(sim);
    const size_t nsteps = (size_t)llround(dur / dt);
    if (nsteps < 2) {
        fprintf(stderr, "owt-hil sim: duration %.3g s is shorter than two steps of %.3g s\n", dur, dt);
        status = 2;
        goto out;
    }
    s.fa = malloc((nsteps + 1) * sizeof *s.fa);
    s.ss = malloc((nsteps + 1) * sizeof *s.ss);
    s.mfa = malloc((nsteps + 1) * sizeof *s.mfa);
    s.mss = malloc((nsteps + 1) * sizeof *s.mss);
    s.mlfa = malloc((nsteps + 1) * sizeof *s.mlfa);
    if (!s.fa || !s.ss || !s.mfa || !s.mss || !s.mlfa) {
        fprintf(stderr, "owt-hil sim: out of memory\n");
        goto out;
    }
    snprintf(path, sizeof path, "%s/timeseries.csv", a.out_dir);
    snprintf(tmp, sizeof tmp, "%s.part", path);
    if (!(f = fopen(tmp, "w"))) {
        fprintf(stderr, "owt-hil sim: cannot write %s: %s\n", tmp, strerror(errno));
        goto out;
    }
    write_header(f);
    struct owt_sim_out o;
    for (size_t k = 0; k <= nsteps; k++) {
        rc = k == 0 ? owt_sim_output(sim, &o) : owt_sim_step(sim, NULL, &o);
        if (rc) {
            fprintf(stderr, "owt-hil sim: step %zu (t = %.3f s): %s\n", k, o.t_s, owt_strerror(rc));
            goto out;
        }
        write_row(f, &o);
        s.fa[s.n] = o.nacelle_disp_fa_m;
        s.ss[s.n] = o.nacelle_disp_ss_m;
        s.mfa[s.n] = o.tower_base_moment_fa_Nm;
        s.mss[s.n] = o.tower_base_moment_ss_Nm;
        s.mlfa[s.n] = o.mudline_moment_fa_Nm;
        s.n++;
    }
    if (fclose(f)) {
        f = NULL;
        fprintf(stderr, "owt-hil sim: writing %s failed\n", tmp);
        goto out;
    }
    f = NULL;
    if (rename(tmp, path)) {
        fprintf(stderr, "owt-hil sim: rename %s: %s\n", tmp, strerror(errno));
        goto out;
    }
    /* summary */
    struct owt_fas_opts fo = {1, 0};
    struct owt_peak pk = {0, 0, 0};
    int dfrc = owt_fas_dominant_of(s.fa, s.n, dt, &fo, 0.02, 0.5 / dt, &pk, NULL, NULL);
    snprintf(path, sizeof path, "%s/summary.json", a.out_dir);
    snprintf(tmp, sizeof tmp, "%s.part", path);
    if (!(f = fopen(tmp, "w"))) {
        fprintf(stderr, "owt-hil sim: cannot write %s: %s\n", tmp, strerror(errno));
        goto out;
    }
    const struct owt_model_params *mp = owt_model_params(owt_sim_model(sim));
    fprintf(f, "{\n  \"duration_s\": %.6g,\n  \"dt_s\": %.6g,\n  \"integrator\": \"%s\",\n"
               "  \"fixed_base\": %s,\n  \"flex_base_m\": %.6g,\n  \"soil_omega1_radps\": %.6g,\n",
            (double)nsteps * dt, dt, owt_sim_integrator_name(sim), mp->fixed_base ? "true" : "false",
            mp->z_flex_base_m, owt_sim_omega1_radps(sim));
    if (dfrc == 0)
        fprintf(f, "  \"nacelle_disp_fa_dominant_freq_Hz\": %.6g,\n"
                   "  \"nacelle_disp_fa_fas_peak_m\": %.6g,\n", pk.freq_Hz, pk.amp);
    else
        fprintf(f, "  \"nacelle_disp_fa_dominant_freq_Hz\": null,\n");
    json_stats(f, "nacelle_disp_fa_m", s.fa, s.n, 0);
    json_stats(f, "nacelle_disp_ss_m", s.ss, s.n, 0);
    json_stats(f, "tower_base_moment_fa_Nm", s.mfa, s.n, 0);
    json_stats(f, "tower_base_moment_ss_Nm", s.mss, s.n, 0);
    json_stats(f, "mudline_moment_fa_Nm", s.mlfa, s.n, 1);
    fprintf(f, "}\n");
    if (fclose(f)) {
        f = NULL;
        fprintf(stderr, "owt-hil sim: writing %s failed\n", tmp);
        goto out;
    }
    f = NULL;
    if (rename(tmp, path)) {
        fprintf(stderr, "owt-hil sim: rename %s: %s\n", tmp, strerror(errno));
        goto out;
    }
    status = 0;
out:
    if (f) {
        fclose(f);
        remove(tmp);
    }
    free(s.fa);
    free(s.ss);
    free(s.mfa);
    free(s.mss);
    free(s.mlfa);
    owt_sim_free(&sim);
    owt_cfg_free(&cfg);
    return status;
}
