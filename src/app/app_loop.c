/* app_loop.c: the in-process closed loop of sweep and test (app_loop.h). */
#include "app_loop.h"

#include <math.h>
#include <string.h>

#include "owt/emu.h"

int app_loop_read_bus(struct app_loop *l, const char *bus_path, struct owt_diag *d)
{
    memset(l, 0, sizeof *l);
    owt_emu_params_default(&l->ls.params);
    int rc = owt_cfg_load(bus_path, &l->bus, d);
    if (!rc)
        rc = owt_emu_params_from_cfg(owt_cfg_root(l->bus), &l->ls.params, d);
    if (!rc)
        rc = app_bus_files_read(owt_cfg_root(l->bus), OWT_CFG_REQUIRED, &l->files, d);
    if (!rc) { /* the caller's plant is its own: owt-hil run's turbine_set does not apply */
        owt_cfg_mark_used(owt_cfg_child(owt_cfg_root(l->bus), "turbine_set"));
        rc = owt_cfg_check_unused(l->bus, d);
    }
    if (!rc)
        rc = owt_dbc_load(l->files.dbc, &l->dbc, d);
    if (!rc)
        rc = owt_cfg_load(l->files.busmap, &l->map, d);
    return rc;
}

int app_loop_load_ctl(struct app_loop *l, const char *ctl_path, struct owt_diag *d)
{
    return owt_cfg_load(ctl_path, &l->ctlc, d);
}

int app_loop_create(struct app_loop *l, double dt_s, const struct owt_plant *plant,
                    struct owt_diag *d)
{
    struct owt_ctl_params cp;
    const struct owt_cfg_node *cn = NULL;
    int rc = 0;
    if (l->ctlc) { /* else the caller's l->ls.peer or l->ls.external is the controller */
        cn = owt_cfg_child(owt_cfg_root(l->ctlc), "ctl");
        rc = owt_ctl_params_from_cfg(cn, &cp, d);
        if (!rc) {
            cp.dt_s = dt_s;
            rc = owt_ctl_init(&l->ctl, &cp, NAN);
        }
        if (!rc)
            owt_ctl_loop_law_ref(&l->ctl, &l->ls.law);
    }
    if (!rc) {
        l->ls.dbc = l->dbc;
        l->ls.busmap = owt_cfg_root(l->map);
        l->ls.constants = cn ? owt_cfg_child(cn, "constants") : NULL;
        l->ls.plant = plant;
        l->ls.params.period_s = dt_s;
        rc = owt_ctl_loop_create(&l->ls, &l->loop, d);
    }
    if (!rc)
        rc = owt_cfg_check_unused(l->map, d);
    if (!rc)
        rc = owt_cfg_check_unused(l->ctlc, d);
    return rc;
}

void app_loop_free(struct app_loop *l)
{
    owt_ctl_loop_free(&l->loop);
    owt_dbc_free(&l->dbc);
    owt_cfg_free(&l->map);
    owt_cfg_free(&l->ctlc);
    owt_cfg_free(&l->bus);
}
