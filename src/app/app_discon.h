/* app_discon.h: a DISCON controller library closing the loop in process (`owt-hil sim
 * --discon`): the emulator runtime (owt/emu.h) in lock-step on the in-process loopback bus,
 * mastered by the DISCON host (owt/discon.h) through the same DBC and mapping as
 * owt-discon on CAN, so the controller sees and commands the plant through the same
 * quantization (docs/controllers.md). */
#ifndef APP_DISCON_H
#define APP_DISCON_H

#include "owt/sim.h"

struct owt_sim;

struct app_discon_opts {
    const char *lib, *infile; /* --discon, --discon-infile */
    const char *dbc, *map;    /* NULL: can/owt.dbc, config/busmap_discon.yaml */
    double dt_s;              /* controller period; <= 0: the plant step */
    int individual_pitch;     /* record 28 */
    const char *log;          /* --discon-log: frames received (R) and sent (T) */
    int force;                /* replace an existing --discon-log */
    const char *prog;         /* for messages */
};

struct app_discon;

/* Parse --discon PATH, --discon-infile FILE, --discon-dt S, --dbc FILE, --map FILE,
 * --discon-log FILE, --discon-collective at argv[*i]: 1 consumed, 0 not ours, -1 usage error (printed). */
int app_discon_parse(struct app_discon_opts *o, int argc, char **argv, int *i);

/* Build the loop around sim (borrowed). Messages are printed; returns 0 or the exit status
 * (2 bad input, 1 failure). */
int app_discon_open(const struct app_discon_opts *o, struct owt_sim *sim, struct app_discon **out);
/* One plant step with the controller. 0: *out is the step's output; 1: the controller
 * failed earlier (message printed) and the emulator has now reached its safe state
 * (*out is the output of this step, the last one); < 0 an error (printed). */
int app_discon_step(struct app_discon *a, struct owt_sim_out *out);
/* The last call (status -1) and the counters line; NULL-safe. */
void app_discon_close(struct app_discon **a, int quiet);

#endif
