/* test_emu_alloc.c: no allocation inside the loop after start-up. malloc/calloc/realloc/free
 * are wrapped at link time (-Wl,--wrap=...), so every call from the project's code goes
 * through a counter; the counter is armed only on this (the loop's) thread, after create,
 * and must stay 0 across ticks of every mode, with commands, rejects, the watchdog, every
 * fault kind and the log ring in use (the logger thread's own stdio is not counted). */
#include <errno.h>
#include <stddef.h>

#include "emu_rig.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t m);
void *__real_realloc(void *p, size_t n);
void __real_free(void *p);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t m);
void *__wrap_realloc(void *p, size_t n);
void __wrap_free(void *p);

static _Thread_local int armed;
static _Thread_local unsigned long calls;

void *__wrap_malloc(size_t n)
{
    calls += armed;
    return __real_malloc(n);
}
void *__wrap_calloc(size_t n, size_t m)
{
    calls += armed;
    return __real_calloc(n, m);
}
void *__wrap_realloc(void *p, size_t n)
{
    calls += armed;
    return __real_realloc(p, n);
}
void __wrap_free(void *p)
{
    calls += armed;
    __real_free(p);
}

static void run_mode(int mode)
{
    struct rig r;
    struct owt_emu_params p;
    owt_emu_params_default(&p);
    p.mode = mode;
    p.period_s = 0.001;
    p.watchdog_timeout_s = 0.02;
    p.lock_memory = 0;
    const char *specs[] = {"drop:OWT_NacAcc,p=0.2",
                           "delay:OWT_TwrBase,ticks=2",
                           "repeat:OWT_Status",
                           "corrupt:OWT_State,every=3",
                           "freeze:nacelle_accel_ss_mps2",
                           "noise:nacelle_accel_fa_mps2,sigma=0.01",
                           "bias:nacelle_disp_fa_m,value=0.1"};
    p.n_faults = 7;
    for (size_t i = 0; i < p.n_faults; i++)
        CHECK_OK(owt_emu_fault_parse(specs[i], &p.faults[i], NULL));
    /* the rig's periods are whole multiples of 1 ms */
    CHECK_OK(rig_open(&r, &p));
    struct owt_emu_logger *lg = NULL;
    CHECK_OK(owt_emu_logger_start(r.e, "/dev/null", "/dev/null", "vcan0", &lg, NULL));
    /* the malloc test itself must be able to fail: one counted call proves the wrapper */
    armed = 1;
    void *volatile probe = malloc(16);
    free(probe);
    CHECK_EQ_U64(calls, 2);
    calls = 0;
    struct frame f;
    for (int k = 0; k < 400; k++) {
        if (k % 7 == 0 && k < 200) {
            rig_send(&r, "CTL_Pitch", 0, "PitchCmd", 1.0 + k * 0.01, NULL, 0);
            rig_send(&r, "CTL_Damper", 1, "DamperForceFA", 100.0 * k, "DamperForceSS", 0);
        }
        if (k % 50 == 0) { /* rejects: bad CRC and unknown id */
            f = rig_frame(&r, "CTL_Pitch", 0, "PitchCmd", 2.0, NULL, 0);
            f.data[1] ^= 1;
            owt_bus_send(r.peer, &f);
            f.id = 0x7AB;
            owt_bus_send(r.peer, &f);
        }
        if (mode == OWT_EMU_LOCKSTEP) {
            rig_send(&r, "CTL_Sync", 3, NULL, 0, NULL, 0);
            int n;
            CHECK_OK(owt_emu_lockstep_poll(r.e, &n));
        } else if (mode == OWT_EMU_AFAP) {
            CHECK_OK(owt_emu_step(r.e));
        }
        while (owt_bus_recv(r.peer, &f) == 0)
            ;
    }
    if (mode == OWT_EMU_REALTIME) {
        volatile sig_atomic_t stop = 0;
        CHECK_OK(owt_emu_run(r.e, &stop, 200, NULL));
    }
    armed = 0;
    CHECK_EQ_U64(calls, 0);
    const struct owt_emu_counters *c = owt_emu_counters(r.e);
    CHECK(c->steps >= 200);
    CHECK(c->watchdog_trips >= (mode == OWT_EMU_REALTIME ? 0u : 1u));
    CHECK(mode == OWT_EMU_REALTIME || c->rx_bad_crc == 8);
    CHECK_OK(owt_emu_logger_stop(&lg));
    rig_close(&r);
}

int main(void)
{
    run_mode(OWT_EMU_AFAP);
    run_mode(OWT_EMU_LOCKSTEP);
    run_mode(OWT_EMU_REALTIME);
    return CHECK_DONE();
}
