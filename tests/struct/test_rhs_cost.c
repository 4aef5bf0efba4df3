/* test_rhs_cost.c: the structure's work per step (docs/model.md 9) and the reuse it rests on.
 *
 * 1. Per step of the full plant (BEM rotor held per step, SPI, damper, regular wave on the
 *    mean surface; fixed-step RK4 through ARKODE and in-house, Kutta's third order): the
 *    structural part (M, C, K, the forces of rotation and gravity) is assembled twice, at
 *    t + h/2 and t + h (RK4's stage 3 and the outputs reuse it), the wave loads are integrated
 *    twice and M is factored twice.
 * 2. The reuse is exact: an RHS or matrices at a rotor state met before (with another x)
 *    equal a fresh model's bit for bit, also when the factor was kept at that azimuth while
 *    the rotor speed changed (the rotor-speed DOF: the tables then skipped M). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "sim_fixture.h"

#define NF OWT_MODEL_NF

static void check_counts(const char *integ)
{
    const char *sets[] = {"simulation.use_aero=true", "turbine.damper.enabled=true",
                          "wind.kind=steady", "waves.stretching=mean", NULL};
    struct owt_sim_opts o;
    owt_sim_opts_default(&o);
    o.integrator = integ;
    struct owt_sim *s = sim_fixture(sets, &o);
    CHECK(s != NULL);
    if (!s)
        return;
    struct owt_model *m = owt_sim_model(s);
    struct owt_sim_out out;
    struct owt_sim_cmd cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.flags = OWT_CMD_DAMPER;
    CHECK_OK(owt_sim_step(s, NULL, &out));
    struct owt_model_counts c0, c1;
    owt_model_get_counts(m, &c0);
    const int n = 200;
    for (int k = 0; k < n; k++) {
        cmd.damper_force_N[0] = -2e4 * out.nacelle_vel_fa_mps; /* a controller's command */
        CHECK_OK(owt_sim_step(s, &cmd, &out));
    }
    owt_model_get_counts(m, &c1);
    const double rhs = (double)(c1.rhs_calls - c0.rhs_calls) / n,
                 sa = (double)(c1.struct_assembles - c0.struct_assembles) / n,
                 wv = (double)(c1.wave_integrals - c0.wave_integrals) / n,
                 fc = (double)(c1.factors - c0.factors) / n;
    printf("%s: per step %.2f RHS calls, %.2f structural assemblies, %.2f wave integrals, "
           "%.2f factors\n",
           integ, rhs, sa, wv, fc);
    CHECK(sa <= 2.0);
    CHECK(wv <= 2.0);
    CHECK(fc <= 2.0);
    owt_sim_free(&s);
}

static unsigned long lcg = 4242;
static double urand(double lo, double hi)
{
    lcg = lcg * 6364136223846793005UL + 1442695040888963407UL;
    return lo + (hi - lo) * (double)(lcg >> 11) / 9007199254740992.0;
}

static void random_state(const struct owt_model *m, double *x)
{
    const size_t n = owt_model_n_dof(m), nx = owt_model_n_state(m);
    const int *act = owt_model_dof_index(m);
    for (size_t k = 0; k < n; k++) {
        const double sc = (act[k] == OWT_DOF_PILE_RX || act[k] == OWT_DOF_PILE_RY) ? 0.01 : 1.0;
        x[k] = sc * urand(-1.0, 1.0);
        x[n + k] = sc * urand(-1.0, 1.0);
    }
    if (nx > 2 * n) {
        x[2 * n] = urand(0.0, 20.0);
        x[2 * n + 1] = urand(0.2, 1.2);
    }
}

/* bit for bit (memcmp, not ==: equal bits give equal results downstream) */
static int bits_equal(const void *a, const void *b, size_t n)
{
    return !memcmp(a, b, n);
}

/* a: the model under test (its caches warm), b: a twin that evaluates each state fresh */
static void check_exact(const char *name, const char *const *sets)
{
    struct owt_sim *sa = sim_fixture(sets, NULL), *sb = sim_fixture(sets, NULL);
    CHECK(sa != NULL && sb != NULL);
    if (!sa || !sb) {
        owt_sim_free(&sa);
        owt_sim_free(&sb);
        return;
    }
    struct owt_model *a = owt_sim_model(sa), *b = owt_sim_model(sb);
    const size_t nx = owt_model_n_state(a), n = owt_model_n_dof(a);
    const int rdof = nx > 2 * n;
    struct owt_sim_out o;
    CHECK_OK(owt_sim_step(sa, NULL, &o)); /* the rotor's loads held */
    CHECK_OK(owt_sim_step(sb, NULL, &o));
    static double Ma[NF * NF], Ca[NF * NF], Ka[NF * NF], Mb[NF * NF], Cb[NF * NF], Kb[NF * NF];
    double fa[NF], fb[NF];
    int same = 1;
    for (int c = 0; c < 30; c++) {
        double x1[OWT_MODEL_MAX_X], x2[OWT_MODEL_MAX_X], xa[OWT_MODEL_MAX_X], xb[OWT_MODEL_MAX_X];
        random_state(a, x1);
        random_state(a, x2);
        if (rdof) /* the same azimuth, another speed: the factor is kept, the tables skip M */
            x2[2 * n] = x1[2 * n];
        const double t = urand(0.0, 30.0);
        CHECK_OK(owt_model_rhs(a, t, x1, xa));
        CHECK_OK(owt_model_rhs(a, t, x2, xa));
        CHECK_OK(owt_model_matrices(b, t + 1.0, x1, NULL, NULL, NULL, NULL)); /* elsewhere */
        CHECK_OK(owt_model_rhs(b, t, x2, xb));
        same &= bits_equal(xa, xb, nx * sizeof *xa);
        /* the matrices at the second state: M is needed now */
        CHECK_OK(owt_model_matrices(a, t, x2, Ma, Ca, Ka, fa));
        CHECK_OK(owt_model_matrices(b, t + 1.0, x1, NULL, NULL, NULL, NULL));
        CHECK_OK(owt_model_matrices(b, t, x2, Mb, Cb, Kb, fb));
        same &= bits_equal(Ma, Mb, sizeof Ma) && bits_equal(Ca, Cb, sizeof Ca) &&
                bits_equal(Ka, Kb, sizeof Ka) && bits_equal(fa, fb, sizeof fa);
    }
    printf("%s: the RHS and matrices at a repeated rotor state %s a fresh evaluation's\n", name,
           same ? "equal" : "DIFFER FROM");
    CHECK(same);
    owt_sim_free(&sa);
    owt_sim_free(&sb);
}

int main(void)
{
    check_counts("arkode-erk");
    check_counts("rk4");
    check_counts("arkode-erk3"); /* Kutta's 3 stages: t, t + h/2, t + h */
    const char *spi[] = {"simulation.use_aero=true", "turbine.damper.enabled=true",
                         "wind.kind=steady", NULL};
    check_exact("prescribed speed, SPI, damper", spi);
    const char *rdof[] = {"simulation.use_aero=true", "simulation.rotor_speed_dof=true",
                          "wind.kind=steady", NULL};
    check_exact("rotor-speed DOF", rdof);
    return CHECK_DONE();
}
