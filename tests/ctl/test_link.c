/* test_link.c: the controller's bus side (owt_ctl_link) against the real emulator runtime
 * (owt/emu.h) on the loopback backend, in lock-step, with the emulator tests' DBC, mapping
 * and toy plant (tests/bus): every step's answer completes, decoded values equal the
 * emulator's outputs to the DBC resolution, commands arrive E2E-valid and are applied at the
 * next step, and the damper law closes the loop with the right sign (the toy tower's ring-down
 * is damped, reaction -F on the nacelle). */
#include "ctl_rig.h"

/* Run n lock-step steps with the damper in mode; returns the RMS of the fore-aft
 * displacement about its mean over the last `tail` steps. */
static double run(int mode, int n, int tail, int *bad)
{
    struct rig r;
    struct owt_ctl c;
    struct owt_ctl_link *l = NULL;
    int rc = ctl_rig_open(&r, mode, &c, &l);
    if (rc) {
        (*bad)++;
        if (rc == -2)
            rig_close(&r);
        return NAN;
    }
    CHECK_EQ_U64(owt_ctl_link_n_required(l), 1); /* OWT_NacAcc, 10 ms; OWT_State is 20 ms+ */
    double sum = 0, sum2 = 0, last_cmd = 0;
    int incomplete = 0, cmd_mismatch = 0, val_mismatch = 0;
    for (int k = 0; k < n; k++) {
        struct frame f;
        owt_ctl_link_begin_step(l);
        CHECK_OK(owt_ctl_link_sync_frame(l, (unsigned long long)k, 0, &f));
        CHECK_OK(owt_bus_send(r.peer, &f));
        if (k == 0) { /* a start-up retry (same bytes) must not step the emulator twice */
            CHECK_OK(owt_ctl_link_sync_frame(l, 0, 1, &f));
            CHECK_OK(owt_bus_send(r.peer, &f));
        }
        int steps = 0, total = 0;
        do {
            CHECK_OK(owt_emu_lockstep_poll(r.e, &steps));
            total += steps;
        } while (steps);
        if (total != 1)
            incomplete++;
        int complete = 0;
        while (owt_bus_recv(r.peer, &f) == 0)
            complete |= owt_ctl_link_rx(l, &f);
        if (!complete)
            incomplete++;
        /* the command sent after step k-1 was applied at the start of step k */
        if (k > 0 && fabs(owt_emu_command(r.e)->damper_force_N[0] - last_cmd) > 5.0 + 1e-9)
            cmd_mismatch++; /* 10 N per bit: rounding to nearest is within 5 N */
        const struct owt_sim_out *o = owt_emu_output(r.e);
        if (fabs(owt_ctl_link_input(l)->nacelle_accel_mps2[0] - o->nacelle_accel_fa_mps2) >
            0.0005 + 1e-12)
            val_mismatch++; /* 0.001 m/s^2 per bit */
        struct owt_ctl_out out;
        owt_ctl_step(&c, owt_ctl_link_input(l), &out);
        struct frame fr[4];
        size_t nf = owt_ctl_link_command_frames(l, &out, fr, 4);
        CHECK_EQ_U64(nf, 2); /* CTL_Pitch, CTL_Damper */
        for (size_t i = 0; i < nf; i++)
            CHECK_OK(owt_bus_send(r.peer, &fr[i]));
        if (owt_ctl_link_heartbeat_frame(l, 1, &f) == 0)
            CHECK_OK(owt_bus_send(r.peer, &f));
        last_cmd = out.damper_force_N[0];
        if (k >= n - tail) {
            sum += o->nacelle_disp_fa_m;
            sum2 += o->nacelle_disp_fa_m * o->nacelle_disp_fa_m;
        }
    }
    CHECK_EQ_I64(incomplete, 0);
    CHECK_EQ_I64(cmd_mismatch, 0);
    CHECK_EQ_I64(val_mismatch, 0);
    CHECK_EQ_U64(owt_emu_counters(r.e)->rx_bad_crc, 0);
    CHECK_EQ_U64(owt_emu_counters(r.e)->rx_sync, (uint64_t)n);
    CHECK_EQ_U64(owt_emu_counters(r.e)->rx_bad_counter, 0);
    CHECK_EQ_U64(owt_emu_counters(r.e)->rx_sync_dup, 1);   /* the start-up retry: answer re-sent */
    CHECK_EQ_U64(owt_ctl_link_stats(l)->rx_duplicates, 1); /* its NacAcc frame, recognised */
    CHECK_EQ_U64(owt_emu_counters(r.e)->steps, (uint64_t)n);
    CHECK_EQ_U64(owt_ctl_link_stats(l)->rx_bad_crc, 0);
    CHECK(!(owt_emu_flags(r.e) & OWT_EMU_F_WATCHDOG));
    owt_ctl_link_free(&l);
    rig_close(&r);
    double mean = sum / tail;
    return sqrt(fmax(sum2 / tail - mean * mean, 0));
}

int main(void)
{
    int bad = 0;
    /* Toy tower: M = 1e6 kg, 0.5 Hz, 1 % damping, a 2 MN thrust step at t = 0. Active
     * feedback with 1.5e5 N s/m adds c/(2 M w) = 2.4 % (the estimator's lead at 0.5 Hz is
     * 3 deg: negligible), so over 20..30 s the ring-down amplitude ratio is
     * exp(-(0.034 - 0.01) * pi * 25) ~ 0.15 of the undamped one. */
    double off = run(OWT_CTL_DAMPER_OFF, 3000, 1000, &bad);
    double on = run(OWT_CTL_DAMPER_ACTIVE, 3000, 1000, &bad);
    printf("ring-down rms 20..30 s: damper off %.6g m, active %.6g m (ratio %.3f)\n", off, on,
           on / off);
    CHECK_EQ_I64(bad, 0);
    CHECK(off > 0.01);
    /* ideal ratio 0.15; allow the window/phase spread up to 0.25 */
    CHECK(on < 0.25 * off);
    CHECK(on > 0.05 * off);
    return CHECK_DONE();
}
