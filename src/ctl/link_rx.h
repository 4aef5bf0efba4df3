/* link_rx.h: what the reference controller's and the DISCON host's sides of the CAN matrix
 * (ctl_link.c, discon_link.c) share: a bound message with its signals and E2E receive
 * state, and the one receive path (length and E2E checks, re-sent copies recognised, signals
 * decoded into a value table, the lock-step "answer complete" bookkeeping). Private to
 * src/ctl; defined in ctl_link.c. */
#ifndef OWT_CTL_LINK_RX_H
#define OWT_CTL_LINK_RX_H

#include <stddef.h>
#include <stdint.h>

#include "owt/busmap.h"
#include "owt/ctl.h"
#include "owt/e2e.h"
#include "owt/frame.h"

struct link_sig {
    const struct owt_dbc_signal *sig;
    int slot;     /* index into the side's value table (received) or command table (sent) */
    double k;     /* DBC unit per SI unit */
    double value; /* constant (physical, DBC unit), slot -1: owt-ctl's mapping constants */
};

struct link_msg {
    struct owt_busmap_tx msg; /* the message, its E2E layout (and, sent, its alive counter) */
    size_t nsig;
    struct link_sig sig[OWT_BUSMAP_MAX_SIG];
    struct owt_e2e_rx rx;
    int required, seen;
    uint8_t last_len;
    uint8_t last_data[FRAME_MAX_LEN];
};

/* The received side of a link: the messages the emulator sends and the values decoded. */
struct link_rx {
    struct link_msg *in;
    size_t nin, n_required, n_seen;
    double *vals; /* by slot */
    int *have;
    struct owt_ctl_link_stats *st;
};

/* One bound message (owt_busmap_bind) with its signals; E2E receive state reset. */
void link_msg_from_bound(struct link_msg *lm, const struct owt_busmap_message *bm);

/* What both sides hold: the messages received (rx.in) and sent (cmd), SYNC, heartbeat. */
struct link {
    struct link_msg in[OWT_BUSMAP_MAX_MSG];
    struct link_msg cmd[OWT_BUSMAP_MAX_MSG];
    size_t ncmd;
    struct link_rx rx;
    int has_sync, has_hb;
    struct owt_busmap_sync sync;
    struct owt_busmap_tx hb;
    const struct owt_dbc_signal *hb_state;
    struct owt_ctl_link_stats st;
};

/* The mapping bound selectively to dbc with take() (*bm, freed by the caller) and size
 * zeroed bytes for the side's link object (*obj, freed by the caller with free()). */
int link_map(const struct owt_dbc *dbc, const struct owt_cfg_node *busmap,
             int (*take)(void *, enum owt_busmap_dir, const struct owt_busmap_quantity *,
                         const char *),
             size_t size, void **obj, struct owt_busmap **bm, struct owt_diag *d);

/* k from the bound mapping: its tx messages received (those due every step of dt_s required
 * for a complete answer, decoded into vals/have by slot), its rx messages sent, SYNC and
 * heartbeat. */
void link_bind(struct link *k, const struct owt_busmap *bm, double dt_s, double *vals, int *have);

/* The SYNC of a step (OWT_E_NOTFOUND when the mapping has none). */
int link_sync_frame(struct link *k, unsigned long long step, int resend, struct frame *f);

/* A new lock-step step: no required message seen yet. */
void link_rx_begin_step(struct link_rx *r);

/* One received frame: -1 not used (unknown, short, bad CRC, a re-sent copy), 0 used, 1 used
 * and the step's answer is now complete. Counts into r->st. Allocates nothing. */
int link_rx_frame(struct link_rx *r, const struct frame *f);

/* The VAL_ entry of the received signal in the given slot (the matrix version a side
 * expects), 0 when none. */
int link_rx_choice(const struct link_rx *r, int slot);

/* The command frames (at most max) with the values v by command slot (SI units), a slot -1
 * signal its constant; E2E-protected. Returns how many. */
size_t link_command_frames(struct link *k, const double *v, struct frame *fr, size_t max);

/* The heartbeat frame with its state signal, E2E-protected (OWT_E_NOTFOUND when the mapping
 * has none). */
int link_heartbeat_frame(struct link *k, unsigned state, struct frame *f);

#endif
