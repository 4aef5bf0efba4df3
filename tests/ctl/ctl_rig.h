/* ctl_rig.h: the controller's side on the emulator rig of the bus tests (tests/bus/emu_rig.h:
 * the toy plant, test DBC and mapping on the loopback backend): the emulator in lock-step at
 * 10 ms (watchdog 10 s), the damper law in damper_mode (1.5e5 N s/m, at most 2e5 N, pitch
 * held) and its owt_ctl_link on the rig's peer end. */
#ifndef OWT_TEST_CTL_RIG_H
#define OWT_TEST_CTL_RIG_H

#include "check.h"
#include "../bus/emu_rig.h"
#include "owt/ctl.h"

/* 0; -1 when the rig did not open; -2 when the link was refused (the rig is open: close
 * it), the reason on stderr. */
static inline int ctl_rig_open(struct rig *r, int damper_mode, struct owt_ctl *c,
                               struct owt_ctl_link **l)
{
    *l = NULL;
    struct owt_emu_params p;
    owt_emu_params_default(&p);
    p.mode = OWT_EMU_LOCKSTEP;
    p.period_s = 0.01;
    p.watchdog_timeout_s = 10;
    if (rig_open(r, &p))
        return -1;
    struct owt_ctl_params cp;
    owt_ctl_params_default(&cp);
    cp.dt_s = 0.01;
    cp.damper.mode = damper_mode;
    cp.damper.gain_Nspm = 1.5e5;
    cp.damper.force_max_N = 2e5;
    cp.pitch.law = OWT_CTL_PITCH_HOLD;
    CHECK_OK(owt_ctl_init(c, &cp, 0));
    struct owt_diag d = {0};
    CHECK_OK(owt_ctl_link_create(r->db, owt_cfg_root(r->map), NULL, cp.dt_s, l, &d));
    if (!*l) {
        fprintf(stderr, "%s\n", d.msg);
        return -2;
    }
    return 0;
}

#endif
