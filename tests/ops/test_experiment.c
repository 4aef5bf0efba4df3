/* test_experiment.c: the experiment file, matrix expansion with baselines, per-case metrics
 * from a time-series CSV (closed forms of a sine) and the CSV/report writers
 * (src/app/app_experiment.c). */
#include <stdio.h>
#include <unistd.h>

#include "check.h"
#include "../../src/app/app_experiment.h"
#include "owt/ctl.h"

#define PI_ 3.14159265358979323846

static const char spec_text[] =
    "experiment:\n"
    "  title: test matrix\n"
    "  emulator_config: emu.yaml\n"
    "  controller_config: ctl.yaml\n"
    "  bus_config: bus.yaml\n"
    "  duration_s: 100\n"
    "  quick_duration_s: 20\n"
    "  settle_s: 10\n"
    "  dt_s: 0.05\n"
    "  ctl_set: [ctl.damper.force_max_N=3e4]\n"
    "  compare: damper\n"
    "  baseline: off\n"
    "  matrix:\n"
    "    - dimension: damper\n"
    "      options:\n"
    "        - {name: off, ctl_mode: off, set: [turbine.damper=false]}\n"
    "        - {name: passive, ctl_mode: passive, quick: false}\n"
    "        - {name: active, ctl_mode: active}\n"
    "    - dimension: wind\n"
    "      options:\n"
    "        - {name: 8mps, set: [wind.mean_speed_mps=8]}\n"
    "        - {name: 14mps, set: [wind.mean_speed_mps=14], quick: false,\n"
    "           ctl_set: [ctl.pitch.law=schedule], ctl_config: ctl14.yaml}\n";

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    fputs(text, f);
    fclose(f);
}

/* the report names each case's controller and carries the tower-base moment RMS */
static void check_report_labels(const char *path, const struct exp_spec *s,
                                const struct exp_case *c1)
{
    char ctl[EXP_SET];
    exp_case_controller(s, c1, ctl, sizeof ctl);
    CHECK_STR(ctl, "owt-ctl active (ctl.damper.force_max_N=3e4)");
    FILE *fp = fopen(path, "r");
    char line[2048];
    int has_ctl = 0, has_rms_mb = 0;
    while (fp && fgets(line, sizeof line, fp)) {
        has_ctl |=
            strstr(line, "| active-8mps | owt-ctl active (ctl.damper.force_max_N=3e4) |") != NULL;
        has_rms_mb |= strstr(line, "| RMS Mb fa (MNm) |") != NULL;
    }
    if (fp)
        fclose(fp);
    CHECK(has_ctl);
    CHECK(has_rms_mb);
}

int main(void)
{
    char dir[] = "/tmp/owt_exp_testXXXXXX", path[512], csv[512];
    CHECK(mkdtemp(dir) != NULL);
    snprintf(path, sizeof path, "%s/exp.yaml", dir);
    write_file(path, spec_text);
    char bus[512];
    snprintf(bus, sizeof bus, "%s/bus.yaml", dir);
    write_file(bus, "dbc: owt.dbc\nbusmap: busmap.yaml\nmode: lockstep\n");
    static struct exp_spec s;
    struct owt_diag d = {0};
    CHECK_OK(exp_load(path, &s, &d));
    if (d.msg[0])
        fprintf(stderr, "%s:%d: %s\n", d.file, d.line, d.msg);
    CHECK_EQ_U64(s.n_dim, 2);
    CHECK_EQ_I64(s.compare_dim, 0);
    CHECK_EQ_I64(s.baseline_opt, 0);
    CHECK(strstr(s.emu_config, dir) != NULL); /* relative to the experiment file */
    CHECK(strstr(s.busmap, "busmap.yaml") != NULL && strstr(s.busmap, dir) != NULL);
    static struct exp_case c[EXP_MAX_CASES];
    size_t n = exp_expand(&s, 0, c, EXP_MAX_CASES);
    CHECK_EQ_U64(n, 6);
    CHECK_STR(c[0].label, "off-8mps");
    CHECK_STR(c[5].label, "active-14mps");
    CHECK_EQ_I64(c[5].ctl_mode, OWT_CTL_DAMPER_ACTIVE);
    CHECK_EQ_I64(c[0].ctl_mode, OWT_CTL_DAMPER_OFF);
    CHECK_EQ_I64(c[0].baseline, -1);
    CHECK_EQ_I64(c[5].baseline, 1); /* off-14mps */
    CHECK_EQ_I64(c[2].baseline, 0); /* passive-8mps */
    /* owt-ctl overrides: experiment-wide and per option; an option's ctl_config wins */
    CHECK_EQ_U64(s.common.n_ctl_set, 1);
    CHECK_STR(s.common.ctl_set[0], "ctl.damper.force_max_N=3e4");
    CHECK_EQ_U64(s.dim[1].opt[1].n_ctl_set, 1);
    CHECK_STR(s.dim[1].opt[1].ctl_set[0], "ctl.pitch.law=schedule");
    CHECK(strstr(c[0].ctl_config, "/ctl.yaml") != NULL && strstr(c[0].ctl_config, dir) != NULL);
    CHECK(strstr(c[5].ctl_config, "/ctl14.yaml") != NULL && strstr(c[5].ctl_config, dir) != NULL);
    n = exp_expand(&s, 1, c, EXP_MAX_CASES);
    CHECK_EQ_U64(n, 2);
    CHECK_STR(c[1].label, "active-8mps");
    CHECK_EQ_I64(c[1].baseline, 0);

    /* metrics of x = 0.3 + A sin(2 pi f t), moment = M sin: rms about the mean A/sqrt 2,
     * peak A, DF f (on a bin: 80 s record, 0.1625 Hz = bin 13 at df 1/80 - close to the
     * 0.16 Hz tower mode), moment extremes +-M, DEL: the record holds 13 whole cycles of range
     * 2M, so DEL = 2M (13 / N_eq)^(1/4) with N_eq = duration. */
    double a[2] = {0.2, 0.1}, mm = 3e7, f = 0.1625;
    static struct exp_metrics m[2];
    for (int k = 0; k < 2; k++) {
        snprintf(csv, sizeof csv, "%s/case%d.csv", dir, k);
        FILE *fp = fopen(csv, "w");
        fprintf(fp, "t_s,nacelle_disp_fa_m,nacelle_disp_ss_m,tower_base_moment_fa_Nm\n");
        for (int i = 0; i < 1800; i++) { /* 0..89.95 s; 10..89.95 s used = 1600 samples */
            double t = i * 0.05;
            fprintf(fp, "%.17g,%.17g,%.17g,%.17g\n", t, 0.3 + a[k] * sin(2 * PI_ * f * t),
                    a[k] * cos(2 * PI_ * f * t), mm * sin(2 * PI_ * f * t));
        }
        fclose(fp);
        CHECK_OK(exp_metrics_from_csv(csv, &s, &m[k], &d));
    }
    CHECK_EQ_U64(m[0].n, 1600);
    CHECK_NEAR(m[0].dt_s, 0.05, 1e-12);
    CHECK_NEAR(m[0].mean_fa_m, 0.3, 1e-12); /* 13 whole periods: the sine averages out */
    CHECK_REL(m[0].rms_fa_m, 0.2 / sqrt(2.0), 1e-9);
    CHECK_REL(m[0].peak_fa_m, 0.2, 1e-3); /* sampled peak: cos(2 pi f dt / 2) > 0.9992 */
    CHECK_NEAR(m[0].df_Hz, f, 1e-9);
    CHECK_REL(m[0].rms_ss_m, 0.2 / sqrt(2.0), 1e-9);
    CHECK(isnan(m[0].stroke_fa_max_m)); /* no damper_stroke_fa_m column */
    CHECK_REL(m[0].mb_max_Nm, mm, 1e-3);
    CHECK_REL(m[0].mb_min_Nm, -mm, 1e-3);
    CHECK_REL(m[0].rms_mb_fa_Nm, mm / sqrt(2.0), 1e-9); /* RMS about the mean: M / sqrt 2 */
    double dur = 1599 * 0.05;
    /* half cycles at the record's ends add at most one range; sampling 1e-3 */
    CHECK_REL(m[0].del_Nm, 2 * mm * pow(13.0 / dur, 0.25), 0.02);
    CHECK_NEAR(exp_reduction_pct(m[1].rms_fa_m, m[0].rms_fa_m), 50.0, 1e-6);
    CHECK(isnan(exp_reduction_pct(1.0, 0.0)));

    snprintf(csv, sizeof csv, "%s/metrics.csv", dir);
    CHECK_OK(exp_write_csv(csv, &s, c, m, 2));
    snprintf(path, sizeof path, "%s/report.md", dir);
    char plots[2][EXP_PATH] = {"", "plots/active-8mps.png"};
    CHECK_OK(exp_write_report(path, &s, c, m, 2, 1, plots));
    FILE *fp = fopen(csv, "r");
    char line[2048];
    int found = 0;
    while (fp && fgets(line, sizeof line, fp))
        if (!strncmp(line, "active-8mps,active,8mps,active,off-8mps,1600,", 45))
            found = strstr(line, ",50.0000,") != NULL;
    if (fp)
        fclose(fp);
    CHECK(found);
    check_report_labels(path, &s, &c[1]);

    /* bad input: unknown baseline names the line */
    static const char bad[] =
        "experiment:\n  emulator_config: a\n  controller_config: b\n"
        "  bus_config: bus.yaml\n"
        "  duration_s: 10\n  dt_s: 0.05\n  compare: damper\n  baseline: none\n"
        "  matrix:\n    - dimension: damper\n      options:\n        - {name: off}\n";
    write_file(path, bad);
    CHECK(exp_load(path, &s, &d) == OWT_E_CONFIG);
    CHECK_EQ_I64(d.line, 8);
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    CHECK(system(cmd) == 0);
    return CHECK_DONE();
}
