/* test_answer.c: the lock-step master's wait for a step's answer (ecu_wait_answer,
 * src/ctl/ecu_bus.h), shared by owt-ctl and owt-discon, over the loop backend with a toy
 * emulator side: an answer already queued ends the wait without a re-send; a silent emulator
 * gets exactly --retries copies of a later step's frames, then the wait gives up (2); the
 * per-frame hook's stop code, a re-send's bus error and the stop flag end it as documented.
 * The outcomes and counts do not depend on how long the waits take. */
#include "check.h"
#include "ecu_bus.h"

struct toy {
    struct owt_bus *master, *emu;
    unsigned answer_id; /* the frame that completes the answer */
    unsigned resends, frames;
    int resend_rc, stop_code;
};

static struct frame mk(unsigned id)
{
    struct frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.len = 1;
    f.data[0] = (unsigned char)id;
    return f;
}

static int toy_resend(void *ctx)
{
    struct toy *t = ctx;
    t->resends++;
    if (t->resend_rc)
        return t->resend_rc;
    struct frame f = mk(0x7);
    return owt_bus_send(t->master, &f);
}

static int toy_frame(void *ctx, const struct frame *f, unsigned long long step, int *complete)
{
    struct toy *t = ctx;
    (void)step;
    if (!f)
        return 0;
    t->frames++;
    if (f->id == t->answer_id)
        *complete = 1;
    return t->stop_code;
}

static struct ecu_answer answer(struct toy *t, const volatile sig_atomic_t *stop)
{
    return (struct ecu_answer){.prog = "test_answer",
                               .bus = t->master,
                               .stop = stop,
                               .retry_ms = 1,
                               .timeout_s = 1e-3,
                               .max_retries = 3,
                               .ctx = t,
                               .resend = toy_resend,
                               .on_frame = toy_frame};
}

int main(void)
{
    static volatile sig_atomic_t stop;
    struct toy t;
    memset(&t, 0, sizeof t);
    CHECK_OK(owt_bus_loop_pair(NULL, &t.master, &t.emu));
    t.answer_id = 0x20;

    /* the answer queued: two frames read, complete at the second, nothing re-sent */
    struct frame a = mk(0x10), b = mk(0x20), got;
    CHECK_OK(owt_bus_send(t.emu, &a));
    CHECK_OK(owt_bus_send(t.emu, &b));
    struct ecu_answer w = answer(&t, &stop);
    CHECK_EQ_I64(ecu_wait_answer(&w, 5), 0);
    CHECK_EQ_U64(t.frames, 2);
    CHECK_EQ_U64(t.resends, 0);
    CHECK_EQ_U64(w.n_retries + w.n_startup_resends, 0);

    /* silent: --retries (3) copies of step 5, each reaching the emulator's side, then 2 */
    t.frames = 0;
    CHECK_EQ_I64(ecu_wait_answer(&w, 5), 2);
    CHECK_EQ_U64(t.resends, 3);
    CHECK_EQ_U64(w.n_retries, 3);
    CHECK_EQ_U64(w.n_startup_resends, 0);
    unsigned copies = 0;
    while (owt_bus_recv(t.emu, &got) == 0)
        copies += got.id == 0x7;
    CHECK_EQ_U64(copies, 3);
    /* the counts add up over steps; step 0 gives up after --timeout, not --retries */
    CHECK_EQ_I64(ecu_wait_answer(&w, 6), 2);
    CHECK_EQ_U64(w.n_retries, 6);
    CHECK_EQ_I64(ecu_wait_answer(&w, 0), 1);
    CHECK_EQ_U64(w.n_retries, 6);

    /* a frame the hook stops on (the emulator's handshake): its code */
    t.stop_code = 2;
    CHECK_OK(owt_bus_send(t.emu, &a));
    CHECK_EQ_I64(ecu_wait_answer(&w, 1), 2);
    CHECK_EQ_U64(t.frames, 1);
    /* ... unless that frame completed the answer */
    CHECK_OK(owt_bus_send(t.emu, &b));
    CHECK_EQ_I64(ecu_wait_answer(&w, 1), 0);
    t.stop_code = 0;

    /* a re-send that fails: its error */
    t.resend_rc = OWT_E_BUSDOWN;
    t.resends = 0;
    CHECK_EQ_I64(ecu_wait_answer(&w, 1), OWT_E_BUSDOWN);
    CHECK_EQ_U64(t.resends, 1);
    t.resend_rc = 0;

    /* a stop request ends the wait after the first empty read, before any re-send */
    stop = 15;
    t.resends = 0;
    CHECK_EQ_I64(ecu_wait_answer(&w, 1), 1);
    CHECK_EQ_U64(t.resends, 0);

    owt_bus_close(&t.master);
    owt_bus_close(&t.emu);
    return CHECK_DONE();
}
