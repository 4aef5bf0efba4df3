/* sim.c: the simulator of owt/simulator.h: model + integrator + loads as a struct owt_plant. */
#include "owt/simulator.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "owt/cfg.h"
#include "owt/integ.h"
#include "owt/modal.h"
#include "owt/model.h"
#include "owt/soil.h"
#include "owt/wave.h"
#include "owt/aero.h"
#include "owt/pitch.h"

#define DEG (M_PI / 180.0)
#define RPM (2.0 * M_PI / 60.0)

enum force_kind { F_NONE = 0, F_CONSTANT, F_STEP, F_SINE };

struct hub_force {
    int kind;
    double fa_N, ss_N, amp_N, freq_Hz, t_step_s, ramp_s;
};

struct owt_sim {
    struct owt_model *model;
    struct owt_integ *integ;
    struct owt_integ_opts iopts;
    struct owt_soil *soil;
    struct owt_wave *wave;
    struct owt_aero *aero;
    struct owt_pitch pitch;
    int use_aero;
    int aero_per_step;   /* simulation.aero_coupling: per_step (1) or per_stage (0) */
    int torque_cmd_seen; /* a generator torque came from the bus: stop using the law */
    struct hub_force hf;
    struct owt_model_in in;
    double dt_s, duration_s, t_s, omega1_radps;
    double pitch0_rad;
    uint64_t step;
    size_t nx;
    double x[OWT_MODEL_MAX_X], x0[OWT_MODEL_MAX_X];
};

void owt_sim_opts_default(struct owt_sim_opts *o)
{
    o->integrator = NULL;
    o->fixed_base = -1;
    o->soil_damping_ratio = -1.0;
    o->dt_s = 0.0;
}

static int rhs_cb(double t, const double *x, double *xd, void *u)
{
    return owt_model_rhs(u, t, x, xd);
}

static double hub_force_at(const struct hub_force *h, double t, int axis)
{
    double base = axis ? h->ss_N : h->fa_N;
    switch (h->kind) {
    case F_CONSTANT:
        return base * (h->ramp_s > 0 && t < h->ramp_s ? t / h->ramp_s : 1.0);
    case F_STEP:
        return t >= h->t_step_s ? base : 0.0;
    case F_SINE:
        return base + (axis ? 0.0 : h->amp_N * sin(2.0 * M_PI * h->freq_Hz * t));
    default:
        return 0.0;
    }
}

void owt_sim_free(struct owt_sim **ps)
{
    if (!ps || !*ps)
        return;
    struct owt_sim *s = *ps;
    owt_integ_free(&s->integ);
    owt_model_free(&s->model);
    owt_aero_free(&s->aero);
    free(s->soil);
    free(s->wave);
    free(s);
    *ps = NULL;
}

static const char *const hub_force_kinds[] = {"none", "constant", "step", "sine", NULL};
#define T_ struct hub_force
static const struct owt_cfg_field hub_force_fields[] = {
    OWT_CFG_ENUM(T_, "kind", kind, hub_force_kinds, F_NONE),
    OWT_CFG_NUM(T_, "fa_N", fa_N, -1e9, 1e9, 0),
    OWT_CFG_NUM(T_, "ss_N", ss_N, -1e9, 1e9, 0),
    OWT_CFG_NUM(T_, "amplitude_N", amp_N, -1e9, 1e9, 0),
    OWT_CFG_NUM(T_, "freq_Hz", freq_Hz, 0, 100, 0),
    OWT_CFG_NUM(T_, "t_step_s", t_step_s, 0, 1e7, 0),
    OWT_CFG_NUM(T_, "ramp_s", ramp_s, 0, 1e7, 0),
};
#undef T_

static int read_hub_force(const struct owt_cfg_node *n, struct hub_force *h, struct owt_diag *d)
{
    memset(h, 0, sizeof *h);
    return n ? owt_cfg_read_fields(n, OWT_CFG_TABLE(hub_force_fields), h, d) : 0;
}

/* Seg outer diameter at height z (waves). */
static double diameter_at(const struct owt_model_params *p, double z)
{
    for (size_t i = 0; i < p->n_seg; i++)
        if (z >= p->seg[i].z0_m && z <= p->seg[i].z1_m && p->seg[i].outer_diameter_m > 0)
            return p->seg[i].outer_diameter_m;
    return 0.0;
}

/* The simulation keys read by sim_read() for the build and start-up. */
struct sim_keys {
    double rpm, az_deg, pitch_deg, sched_wind, omega1;
    int fixed, use_waves, use_soil;
    const char *integ;
};

/* The `simulation` keys as read (sim_fields), before the options apply. */
struct sim_cfg {
    double dt_s, duration_s;
    const char *integ;
    double idt_s, rtol, atol;
    int fixed;
    double rpm, az_deg;
    int rdof;
    double pitch_deg, sched_wind;
    int use_aero, use_waves, use_soil;
    double omega1;
    int coupling;
};

static const char *const couplings[] = {"per_step", "per_stage", NULL};

#define T_ struct sim_cfg
static const struct owt_cfg_field sim_fields[] = {
    OWT_CFG_NUM(T_, "dt_s", dt_s, 1e-5, 10, 0.01),
    OWT_CFG_NUM(T_, "duration_s", duration_s, 0, 1e7, 600),
    OWT_CFG_STR(T_, "integrator", integ, "arkode-erk3"), /* docs/model.md section 6 */
    OWT_CFG_NUM(T_, "integrator_dt_s", idt_s, 0, 10, 0),
    OWT_CFG_NUM(T_, "rtol_ratio", rtol, 1e-14, 1e-1, 1e-6),
    OWT_CFG_NUM(T_, "atol_m", atol, 1e-16, 1, 1e-8),
    OWT_CFG_BOOL(T_, "fixed_base", fixed, 0),
    OWT_CFG_NUM(T_, "rotor_speed_rpm", rpm, 0, 20, 0),
    OWT_CFG_NUM(T_, "azimuth0_deg", az_deg, -360, 360, 0),
    OWT_CFG_BOOL(T_, "rotor_speed_dof", rdof, 0),
    OWT_CFG_NUM(T_, "pitch_deg", pitch_deg, -10, 90, 0),
    OWT_CFG_NUM(T_, "schedule_wind_mps", sched_wind, 0, 50, 0),
    OWT_CFG_BOOL(T_, "use_aero", use_aero, 0),
    OWT_CFG_BOOL(T_, "use_waves", use_waves, 1),
    OWT_CFG_BOOL(T_, "use_soil", use_soil, 1),
    OWT_CFG_NUM(T_, "soil_omega1_radps", omega1, 0, 100, 0),
    OWT_CFG_ENUM(T_, "aero_coupling", coupling, couplings, 0),
};
#undef T_

/* Reading: the `simulation` keys (sim_fields) and the command-line options into s, mp and
 * k. */
static int sim_read(const struct owt_cfg_node *sn, const struct owt_sim_opts *o, struct owt_sim *s,
                    struct owt_model_params *mp, struct sim_keys *k, struct owt_diag *d)
{
    struct sim_cfg c;
    memset(&c, 0, sizeof c);
    memset(k, 0, sizeof *k);
    int rc = owt_cfg_read_fields(sn, OWT_CFG_TABLE(sim_fields), &c, d);
    if (rc == 0)
        rc = read_hub_force(owt_cfg_child(sn, "hub_force"), &s->hf, d);
    if (rc)
        return rc;
    s->dt_s = c.dt_s;
    s->duration_s = c.duration_s;
    k->integ = c.integ;
    k->fixed = c.fixed;
    k->rpm = c.rpm;
    k->az_deg = c.az_deg;
    k->pitch_deg = c.pitch_deg;
    k->sched_wind = c.sched_wind;
    k->use_waves = c.use_waves;
    k->use_soil = c.use_soil;
    k->omega1 = c.omega1;
    const double idt = c.idt_s, rtol = c.rtol, atol = c.atol;
    const int rdof = c.rdof, use_aero = c.use_aero, coupling = c.coupling;
    if (o->integrator)
        k->integ = o->integrator;
    if (o->fixed_base >= 0)
        k->fixed = o->fixed_base;
    if (o->dt_s > 0)
        s->dt_s = o->dt_s;
    owt_integ_opts_default(&s->iopts);
    if (owt_integ_method_from_name(k->integ, &s->iopts.method)) {
        char q[48];
        const struct owt_cfg_node *in = owt_cfg_child(sn, "integrator");
        return owt_diag_set(d, OWT_E_CONFIG,
                            o->integrator ? "--integrator" : owt_cfg_file(in ? in : sn),
                            o->integrator ? 0 : owt_cfg_line(in ? in : sn),
                            "unknown integrator '%s' (rk4, arkode-erk, arkode-erk3, arkode-dopri, "
                            "cvode-bdf)",
                            owt_cfg_quote(k->integ, q, sizeof q));
    }
    if (idt > 0) {
        /* a whole number of integrator steps per plant step (docs: "a divisor of dt_s") */
        const double ratio = s->dt_s / idt, nsub = floor(ratio + 0.5);
        if (nsub < 1 || fabs(ratio - nsub) > 1e-9 * nsub)
            return owt_cfg_error(owt_cfg_child(sn, "integrator_dt_s"), d,
                                 "integrator_dt_s = %g s does not divide the step dt = %g s%s "
                                 "(%.6g sub-steps)",
                                 idt, s->dt_s, o->dt_s > 0 ? " (from the command line)" : "",
                                 ratio);
    }
    s->iopts.dt_s = idt > 0 ? idt : s->dt_s;
    s->iopts.rtol_ratio = rtol;
    s->iopts.atol = atol;
    s->iopts.max_step_s = s->dt_s;
    mp->fixed_base = k->fixed;
    mp->rotor_speed_radps = k->rpm * RPM;
    mp->azimuth0_rad = k->az_deg * DEG;
    mp->rotor_speed_dof = rdof;
    s->pitch0_rad = k->pitch_deg * DEG;
    s->use_aero = use_aero;
    s->aero_per_step = coupling == 0;
    return 0;
}

/* Building: the rotor and pitch actuators, the model, the soil and the waves; L gets the
 * loads (without omega1 and the rotor, attached at start-up). */
static int sim_build(const struct owt_cfg_node *root, const struct owt_cfg_node *sn,
                     const struct owt_sim_opts *o, const struct sim_keys *k, struct owt_sim *s,
                     struct owt_model_params *mp, struct owt_model_loads *L, struct owt_diag *d)
{
    int rc;
    if (s->use_aero) {
        const struct owt_cfg_node *an = owt_cfg_child(root, "aero");
        if (!an)
            return owt_cfg_error(sn, d, "use_aero needs an 'aero' mapping");
        if ((rc = owt_aero_create(an, owt_cfg_child(root, "wind"), &s->aero, d)))
            return rc;
        /* the spread's k from its period and the interval of the rotor's calls: each
         * integrator step of a fixed-step method, else each plant step (owt_sim_step) */
        owt_aero_set_call_step(s->aero, owt_integ_method_fixed_step(s->iopts.method) ? s->iopts.dt_s
                                                                                     : s->dt_s);
        if (k->sched_wind > 0) {
            double pr, w;
            owt_aero_schedule(s->aero, k->sched_wind, &pr, &w);
            s->pitch0_rad = pr;
            mp->rotor_speed_radps = w;
        }
    } else if (owt_cfg_child(root, "aero")) {
        owt_cfg_mark_used(owt_cfg_child(root, "aero"));
        if (owt_cfg_child(root, "wind"))
            owt_cfg_mark_used(owt_cfg_child(root, "wind"));
    }
    {
        /* the pitch actuator (rate and position limits) with or without the rotor's
         * aerodynamics: a pitch command never jumps (docs/bus.md, actuators) */
        struct owt_pitch_params pp;
        owt_pitch_defaults(&pp);
        const struct owt_cfg_node *an = owt_cfg_child(root, "aero");
        const struct owt_cfg_node *pn = an ? owt_cfg_child(an, "pitch") : NULL;
        if (pn && (rc = owt_pitch_params_from_cfg(pn, &pp, d)))
            return rc;
        if ((rc = owt_pitch_init(&s->pitch, &pp, s->pitch0_rad)))
            return rc;
    }
    if ((rc = owt_model_create(mp, &s->model, d)))
        return rc;
    /* soil */
    const struct owt_cfg_node *soiln = owt_cfg_child(root, "soil");
    if (soiln) {
        struct owt_soil_params sp;
        double D = diameter_at(mp, mp->z_mudline_m - 1.0);
        if ((rc = owt_soil_params_from_cfg(soiln, D > 0 ? D : 10.0, mp->z_mudline_m - mp->z_tip_m,
                                           &sp, d)))
            return rc;
        if (o->soil_damping_ratio >= 0)
            sp.damping_ratio = o->soil_damping_ratio;
        if (k->use_soil && !k->fixed) {
            s->soil = malloc(sizeof *s->soil);
            if (!s->soil)
                return OWT_E_NOMEM;
            if ((rc = owt_soil_init(&sp, s->soil, d)))
                return rc;
        }
    }
    if (!k->fixed && !s->soil)
        return owt_cfg_error(
            sn, d, "the soil-pile model (fixed_base: false) needs a 'soil' mapping with use_soil");
    /* waves */
    const struct owt_cfg_node *wn = owt_cfg_child(root, "waves");
    if (wn) {
        struct owt_wave_params wp;
        if ((rc = owt_wave_params_from_cfg(wn, &wp, d)))
            return rc;
        if (k->use_waves && wp.kind != OWT_WAVE_NONE) {
            s->wave = malloc(sizeof *s->wave);
            if (!s->wave)
                return OWT_E_NOMEM;
            if ((rc = owt_wave_init(&wp, s->wave, d)))
                return rc;
        }
    }
    memset(L, 0, sizeof *L);
    L->soil = s->soil;
    L->wave = s->wave;
    L->wave_diameter_m = diameter_at(mp, -1.0);
    return 0;
}

/* Start-up analysis: omega1 for the soil dashpots, the first fore-aft mode of the SPI model
 * (soil springs linearized at rest, no soil damping in the linearization). With a nacelle
 * damper the analysis runs on a copy of the model with the damper locked (its mass riding
 * on the nacelle: the stroke spring made rigid), else a tuned absorber splits the mode in
 * two and neither is "the" tower mode. */
static int sim_omega1(struct owt_sim *s, const struct owt_model_params *mp,
                      const struct owt_model_loads *L, double *omega1, struct owt_diag *d)
{
    struct owt_model *mm = s->model, *locked = NULL;
    int rc;
    if (mp->damper) {
        struct owt_model_params lp = *mp;
        /* the stroke mode at 50 Hz, 300 x the tower's: the tower mode then within
         * ~(0.16/50)^2 = 1e-5 of a rigid attachment */
        lp.damper_stiff_Npm = mp->damper_mass_kg * (2.0 * M_PI * 50.0) * (2.0 * M_PI * 50.0);
        lp.damper_damp_Nspm = 0.0;
        if ((rc = owt_model_create(&lp, &locked, d)))
            return rc;
        mm = locked;
    }
    if ((rc = owt_model_set_loads(mm, L))) {
        owt_model_free(&locked);
        return rc;
    }
    struct owt_modal_result *mr = malloc(sizeof *mr);
    if (!mr) {
        owt_model_free(&locked);
        return OWT_E_NOMEM;
    }
    double xi = owt_soil_set_damping_ratio(s->soil, 0.0);
    rc = owt_modal_analyze(mm, 0.0, NULL, mr);
    owt_soil_set_damping_ratio(s->soil, xi);
    int k = rc ? -1 : owt_modal_find(mr, "tower_fa_1");
    if (k >= 0)
        *omega1 = 2.0 * M_PI * mr->mode[k].freq_Hz;
    free(mr);
    owt_model_free(&locked);
    if (rc || k < 0)
        return owt_diag_set(d, rc ? rc : OWT_E_LINALG, "modal", 0,
                            "no first fore-aft mode found for the soil damping");
    return 0;
}

/* Start-up: the loads attached, the inputs and initial state (simulation.initial; start:
 * static solves the equilibrium under the first step's loads, docs/model.md), the
 * integrator. */
static int sim_start(const struct owt_cfg_node *sn, const char *integ, struct owt_sim *s,
                     struct owt_model_loads *L, struct owt_diag *d)
{
    int rc;
    L->aero = s->aero;
    if ((rc = owt_model_set_loads(s->model, L)))
        return owt_diag_set(d, rc, "model", 0, "cannot attach the loads");
    owt_model_set_aero_per_step(s->model, s->use_aero && s->aero_per_step);
    s->nx = owt_model_n_state(s->model);
    owt_model_initial_state(s->model, s->x0);
    for (int j = 0; j < 3; j++)
        s->in.pitch_rad[j] = s->pitch0_rad;
    /* as owt_sim_step: no stand-in force with the rotor (it entered the outputs at t = 0) */
    s->in.hub_force_N[0] = s->use_aero ? 0.0 : hub_force_at(&s->hf, 0.0, 0);
    s->in.hub_force_N[1] = s->use_aero ? 0.0 : hub_force_at(&s->hf, 0.0, 1);
    owt_model_set_input(s->model, &s->in);
    int start_static = 0;
    double dx0[OWT_MODEL_MAX_X] = {0};
    if ((rc = owt_model_initial_from_cfg(s->model, owt_cfg_child(sn, "initial"), dx0, &start_static,
                                         d)))
        return rc;
    if (start_static && (rc = owt_model_static_solve(s->model, 0.0, s->x0)))
        return owt_diag_set(d, rc, "model", 0, "no static equilibrium found (start: static)");
    for (size_t i = 0; i < s->nx; i++)
        s->x0[i] += dx0[i]; /* offsets from the equilibrium (or from rest) */
    if (start_static && s->aero)
        owt_aero_reset(s->aero); /* the solve's calls leave no history: reset replays it */
    memcpy(s->x, s->x0, s->nx * sizeof *s->x);
    if ((rc = owt_integ_create(&s->iopts, s->nx, rhs_cb, s->model, 0.0, s->x, &s->integ)))
        return owt_diag_set(d, rc, "integrator", 0, "cannot create integrator '%s'", integ);
    return 0;
}

int owt_sim_create(const struct owt_cfg_node *root, const struct owt_sim_opts *o,
                   struct owt_sim **out, struct owt_diag *d)
{
    *out = NULL;
    struct owt_sim_opts defo;
    if (!o) {
        owt_sim_opts_default(&defo);
        o = &defo;
    }
    const struct owt_cfg_node *sn = owt_cfg_child(root, "simulation");
    const struct owt_cfg_node *tn = owt_cfg_child(root, "turbine");
    if (!sn || owt_cfg_kind(sn) != OWT_CFG_MAP)
        return owt_cfg_error(root, d, "missing mapping 'simulation'");
    if (!tn)
        return owt_cfg_error(root, d, "missing mapping 'turbine'");
    struct owt_sim *s = calloc(1, sizeof *s);
    if (!s)
        return OWT_E_NOMEM;
    struct owt_model_params *mp = malloc(sizeof *mp);
    struct sim_keys k = {0}; /* filled by sim_read() before any use */
    struct owt_model_loads L;
    int rc = mp ? 0 : OWT_E_NOMEM;
    if (rc == 0)
        rc = owt_model_params_from_cfg(tn, mp, d);
    if (rc == 0)
        rc = sim_read(sn, o, s, mp, &k, d);
    if (rc == 0)
        rc = sim_build(root, sn, o, &k, s, mp, &L, d);
    if (rc == 0 && s->soil && k.omega1 <= 0)
        rc = sim_omega1(s, mp, &L, &k.omega1, d);
    if (rc == 0) {
        s->omega1_radps = k.omega1;
        L.omega1_radps = k.omega1;
        rc = sim_start(sn, k.integ, s, &L, d);
    }
    free(mp);
    if (rc) {
        owt_sim_free(&s);
        return rc;
    }
    *out = s;
    return 0;
}

int owt_sim_output(struct owt_sim *s, struct owt_sim_out *out)
{
    memset(out, 0, sizeof *out);
    int rc = owt_model_output(s->model, s->t_s, s->x, out);
    out->step = s->step;
    for (int j = 0; j < 3; j++)
        out->pitch_rad[j] = s->in.pitch_rad[j];
    out->gen_torque_Nm = s->in.gen_torque_Nm;
    /* the controller's view of the drivetrain: direct drive (gearbox ratio 1) */
    out->gen_speed_radps = out->rotor_speed_radps;
    out->gen_power_mech_W = out->gen_torque_Nm * out->gen_speed_radps;
    double eff = 1.0;
    if (s->aero)
        eff = owt_aero_gen_efficiency_ratio(s->aero);
    out->gen_power_elec_W = eff * out->gen_power_mech_W;
    out->nacelle_wind_mps = out->hub_wind_mps;
    out->nacelle_wind_dir_rad = 0.0; /* the wind field blows along the rotor axis, no yaw */
    return rc;
}

int owt_sim_set_waves(struct owt_sim *s, const struct owt_wave *w)
{
    if (!s->wave)
        return OWT_E_RANGE;
    memcpy(s->wave, w, sizeof *w);
    return 0;
}

int owt_sim_set_wind(struct owt_sim *s, struct owt_wind *w)
{
    if (!s->aero)
        return OWT_E_RANGE;
    owt_aero_set_wind(s->aero, w);
    return 0;
}

int owt_sim_step(struct owt_sim *s, const struct owt_sim_cmd *cmd, struct owt_sim_out *out)
{
    if (cmd) {
        if (cmd->flags & OWT_CMD_DAMPER) {
            s->in.damper_force_N[0] = cmd->damper_force_N[0];
            s->in.damper_force_N[1] = cmd->damper_force_N[1];
        }
        if (cmd->flags & OWT_CMD_GEN_TORQUE) {
            s->in.gen_torque_Nm = cmd->gen_torque_Nm;
            s->torque_cmd_seen = 1;
        }
        if (cmd->flags & OWT_CMD_GEN_TORQUE_INTERNAL) {
            /* back to the internal law (below; without the rotor's aerodynamics: 0 N.m) */
            s->torque_cmd_seen = 0;
            s->in.gen_torque_Nm = 0;
        }
        if (cmd->flags & OWT_CMD_PITCH)
            owt_pitch_command(&s->pitch, cmd->pitch_cmd_rad);
    }
    /* sample-and-hold at the start of the step */
    s->in.hub_force_N[0] = s->use_aero ? 0.0 : hub_force_at(&s->hf, s->t_s, 0);
    s->in.hub_force_N[1] = s->use_aero ? 0.0 : hub_force_at(&s->hf, s->t_s, 1);
    for (int j = 0; j < 3; j++)
        s->in.pitch_rad[j] = s->pitch.pos_rad[j];
    if (s->use_aero && !s->torque_cmd_seen) {
        /* without a torque command: the configured generator law, at the rotor-speed DOF or
         * the prescribed speed (there the torque is reported only) */
        const struct owt_model_params *mp = owt_model_params(s->model);
        double w =
            mp->rotor_speed_dof ? s->x[owt_model_n_state(s->model) - 1] : mp->rotor_speed_radps;
        s->in.gen_torque_Nm = owt_aero_gen_torque_Nm(s->aero, w);
    }
    owt_model_set_input(s->model, &s->in);
    const double t1 = (double)(s->step + 1) * s->dt_s;
    int rc;
    const int held = s->use_aero && s->aero_per_step;
    /* Inputs are piecewise constant over steps: multistep (BDF) histories and the
     * first-same-as-last stage of Dormand-Prince hold values from the previous inputs, so the
     * adaptive methods restart at each step boundary (the fixed-step ones start every step
     * from f(t_n, y_n) anyway). */
    const int fixed = owt_integ_method_fixed_step(s->iopts.method);
    if (!fixed)
        if ((rc = owt_integ_reset(s->integ, s->t_s, s->x)))
            return rc;
    if (held && fixed) {
        /* aero per integrator step: the rotor is evaluated at each sub-step start (the first
         * one was done at the end of the previous step, with the same pitch) and held */
        long ns = (long)ceil((t1 - s->t_s) / s->iopts.dt_s - 1e-9);
        if (ns < 1)
            ns = 1;
        const double h = (t1 - s->t_s) / (double)ns;
        for (long k = 0; k < ns; k++) {
            const double ta = s->t_s + (double)k * h, tb = k + 1 == ns ? t1 : ta + h;
            if ((rc = owt_model_update_aero(s->model, ta, s->x)) ||
                (rc = owt_integ_advance(s->integ, tb, s->x)))
                return rc;
        }
    } else {
        /* per stage, or an adaptive method (loads then held over the whole step) */
        if (held && (rc = owt_model_update_aero(s->model, s->t_s, s->x)))
            return rc;
        if ((rc = owt_integ_advance(s->integ, t1, s->x)))
            return rc;
    }
    if ((rc = owt_pitch_step(&s->pitch, s->dt_s)))
        return rc;
    /* the pitch actuator's position at t1 holds over the next step; the outputs at t1
     * and (per step) the loads held from t1 use it */
    for (int j = 0; j < 3; j++)
        s->in.pitch_rad[j] = s->pitch.pos_rad[j];
    owt_model_set_input(s->model, &s->in);
    s->t_s = t1;
    s->step++;
    if (held && (rc = owt_model_update_aero(s->model, s->t_s, s->x)))
        return rc;
    if (out)
        return owt_sim_output(s, out);
    return 0;
}

int owt_sim_reset(struct owt_sim *s)
{
    s->t_s = 0;
    s->step = 0;
    memcpy(s->x, s->x0, s->nx * sizeof *s->x);
    memset(s->in.damper_force_N, 0, sizeof s->in.damper_force_N);
    s->in.gen_torque_Nm = 0;
    s->torque_cmd_seen = 0;
    for (int j = 0; j < 3; j++)
        s->in.pitch_rad[j] = s->pitch0_rad;
    owt_pitch_init(&s->pitch, &s->pitch.p, s->pitch0_rad);
    if (s->use_aero)
        owt_aero_reset(s->aero); /* warm start and twist: a replay is bit-identical */
    owt_model_set_input(s->model, &s->in);
    owt_model_set_aero_per_step(s->model, s->use_aero && s->aero_per_step); /* drops held loads */
    return owt_integ_reset(s->integ, 0.0, s->x);
}

static int plant_step(void *ctx, const struct owt_sim_cmd *cmd, struct owt_sim_out *out)
{
    return owt_sim_step(ctx, cmd, out);
}

static int plant_reset(void *ctx)
{
    return owt_sim_reset(ctx);
}

void owt_sim_plant(struct owt_sim *s, struct owt_plant *p)
{
    p->ctx = s;
    p->dt_s = s->dt_s;
    p->step = plant_step;
    p->reset = plant_reset;
}

double owt_sim_dt_s(const struct owt_sim *s)
{
    return s->dt_s;
}
double owt_sim_duration_s(const struct owt_sim *s)
{
    return s->duration_s;
}
double owt_sim_time_s(const struct owt_sim *s)
{
    return s->t_s;
}
double owt_sim_omega1_radps(const struct owt_sim *s)
{
    return s->omega1_radps;
}
struct owt_model *owt_sim_model(struct owt_sim *s)
{
    return s->model;
}
const struct owt_aero *owt_sim_aero(const struct owt_sim *s)
{
    return s->aero;
}
const char *owt_sim_integrator_name(const struct owt_sim *s)
{
    return owt_integ_method_name(s->iopts.method);
}
