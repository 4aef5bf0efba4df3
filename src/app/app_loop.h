/* app_loop.h: the reference controller closed in this process through the loop backend
 * (owt/ctl_loop.h), set up as `owt-hil sweep` and `owt-hil test` both set it up: the bus
 * settings file (emulator parameters, the DBC and the mapping it names), then the
 * controller's configuration (ctl:) and its law, then the loop on a plant.
 *
 *   app_loop_read_bus(&l, bus_path, &d);     l.ls.params may be adjusted (faults) here
 *   app_loop_load_ctl(&l, ctl_path, &d);     l.ctlc may take --set overrides here
 *   app_loop_create(&l, dt_s, &plant, &d);   l.loop runs; l.dbc is the matrix
 *   app_loop_free(&l);
 *
 * Each returns 0 or a negative code with d filled (file and line of the input). */
#ifndef APP_LOOP_H
#define APP_LOOP_H

#include <limits.h>

#include "app_bus_files.h"
#include "owt/cfg.h"
#include "owt/ctl.h"
#include "owt/ctl_loop.h"
#include "owt/dbc.h"

struct app_loop {
    struct owt_ctl_loop_setup ls; /* params from the bus file; dbc, busmap, law at create */
    struct owt_cfg *bus, *map, *ctlc;
    struct owt_dbc *dbc;
    struct owt_ctl ctl;
    struct owt_ctl_loop *loop;
    struct app_bus_files files; /* as the bus file names them */
};

/* Zero l, read the bus file (every key used), load its DBC and mapping. */
int app_loop_read_bus(struct app_loop *l, const char *bus_path, struct owt_diag *d);
/* Load the controller's configuration file into l->ctlc. */
int app_loop_load_ctl(struct app_loop *l, const char *ctl_path, struct owt_diag *d);
/* The reference law at step dt_s (owt-ctl --dt) from l->ctlc's ctl:, and the loop on plant
 * (borrowed: it outlives the loop); then every key of the mapping and of l->ctlc used.
 * Without app_loop_load_ctl (l->ctlc NULL) no law: the controller is what the caller set in
 * l->ls (peer, external with iface). */
int app_loop_create(struct app_loop *l, double dt_s, const struct owt_plant *plant,
                    struct owt_diag *d);
void app_loop_free(struct app_loop *l); /* after any of the above, or none (zeroed) */

#endif
