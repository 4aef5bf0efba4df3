/* emu_rig.h: test rig for the emulator on the loopback backend: test DBC + mapping, the toy
 * plant, and a peer endpoint that plays the controller (E2E-protected command frames). */
#ifndef OWT_TEST_EMU_RIG_H
#define OWT_TEST_EMU_RIG_H

#include "check.h"
#include "owt/bus.h"
#include "owt/cfg.h"
#include "owt/dbc.h"
#include "owt/e2e.h"
#include "owt/emu.h"
#include "toy_plant.h"

struct rig {
    struct owt_dbc *db;
    struct owt_cfg *map;
    struct owt_bus *emu_bus, *peer;
    struct toy_plant tp;
    struct owt_plant pl;
    struct owt_emu *e;
    uint8_t ctr[8];
};

static inline int rig_open_files(struct rig *r, const struct owt_emu_params *p, const char *dbc,
                                 const char *busmap)
{
    memset(r, 0, sizeof *r);
    char path[512];
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_dbc_load(check_source_path(path, sizeof path, dbc), &r->db, &d);
    if (rc == 0)
        rc = owt_cfg_load(check_source_path(path, sizeof path, busmap), &r->map, &d);
    struct owt_bus_opts o = {.fd = 1, .queue_len = 4096};
    if (rc == 0)
        rc = owt_bus_loop_pair(&o, &r->emu_bus, &r->peer);
    toy_plant_init(&r->tp, p->period_s);
    r->pl = toy_plant_iface(&r->tp);
    struct owt_emu_setup s = {.dbc = r->db,
                              .busmap = owt_cfg_root(r->map),
                              .bus = r->emu_bus,
                              .plant = &r->pl,
                              .params = *p};
    if (rc == 0)
        rc = owt_emu_create(&s, &r->e, &d);
    if (rc < 0)
        fprintf(stderr, "rig_open: %s: %s\n", d.msg, owt_strerror(rc));
    return rc;
}

static inline int rig_open(struct rig *r, const struct owt_emu_params *p)
{
    return rig_open_files(r, p, "tests/bus/emu_test.dbc", "tests/bus/emu_test_busmap.yaml");
}

static inline void rig_close(struct rig *r)
{
    owt_emu_free(&r->e);
    owt_bus_close(&r->emu_bus);
    owt_bus_close(&r->peer);
    owt_cfg_free(&r->map);
    owt_dbc_free(&r->db);
}

/* Build a frame of message mname with up to 4 signal values (NULL name ends the list),
 * E2E-protected with the peer's next counter for that message (slot). */
static inline struct frame rig_frame4(struct rig *r, const char *mname, int slot,
                                      const char *const *sig, const double *val)
{
    const struct owt_dbc_message *m = owt_dbc_find_message(r->db, mname);
    struct frame f;
    memset(&f, 0, sizeof f);
    f.id = m->id;
    f.len = m->size_B;
    for (int i = 0; i < 4 && sig[i]; i++)
        owt_dbc_encode(owt_dbc_find_signal(m, sig[i]), f.data, f.len, val[i], NULL);
    struct owt_e2e_layout lo;
    if (owt_e2e_layout(m, &lo) == 0)
        owt_e2e_protect(&lo, f.data, r->ctr[slot]++ & 15);
    return f;
}

/* Build a frame of message mname with up to 2 signal values (physical, DBC units),
 * E2E-protected with the peer's next counter for that message (slot). */
static inline struct frame rig_frame(struct rig *r, const char *mname, int slot, const char *s1,
                                     double v1, const char *s2, double v2)
{
    const char *sig[3] = {NULL, NULL, NULL};
    double val[2] = {0, 0};
    int k = 0;
    if (s1) {
        sig[k] = s1;
        val[k++] = v1;
    }
    if (s2) {
        sig[k] = s2;
        val[k++] = v2;
    }
    return rig_frame4(r, mname, slot, sig, val);
}

/* As rig_frame, but s1 gets raw value raw1 written directly (past the DBC's [min|max], which
 * the encoder would saturate), so out-of-range values can be put on the bus. */
static inline struct frame rig_frame_raw(struct rig *r, const char *mname, int slot, const char *s1,
                                         int64_t raw1, const char *s2, double v2)
{
    struct frame f = rig_frame(r, mname, slot, NULL, 0, s2, v2);
    const struct owt_dbc_message *m = owt_dbc_find_message(r->db, mname);
    owt_dbc_put_raw(owt_dbc_find_signal(m, s1), f.data, f.len, (uint64_t)raw1);
    struct owt_e2e_layout lo;
    if (owt_e2e_layout(m, &lo) == 0)
        owt_e2e_protect(&lo, f.data, (uint8_t)((r->ctr[slot] - 1) & 15));
    return f;
}

static inline int rig_send(struct rig *r, const char *mname, int slot, const char *s1, double v1,
                           const char *s2, double v2)
{
    struct frame f = rig_frame(r, mname, slot, s1, v1, s2, v2);
    return owt_bus_send(r->peer, &f);
}

#endif
