/* emu_log.c: the non-RT consumer of the emulator's log ring: a thread that wakes every
 * 10 ms, drains the ring and writes a candump -l log (frames sent and received) and,
 * optionally, a CSV of applied commands with their step index. The loop never waits for
 * it: a full ring is counted (log_dropped) by the producer. */
#include <errno.h>
#include <inttypes.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>

#include "emu_impl.h"
#include "owt/canlog.h"
#include "owt/out.h"

#define DRAIN_BATCH 256

struct owt_emu_logger {
    struct owt_emu *e;
    FILE *log, *cmd;
    struct owt_out log_out, cmd_out; /* created O_EXCL|O_NOFOLLOW, written in place */
    char iface[32];
    int asc; /* the log is Vector ASC (its name ends in .asc) */
    struct owt_asc_writer aw;
    pthread_t th;
    atomic_int stop;
    int err;
    struct owt_emu_rec buf[DRAIN_BATCH];
};

static void write_recs(struct owt_emu_logger *lg, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        const struct owt_emu_rec *r = &lg->buf[i];
        int64_t t = r->t_ns < 0 ? 0 : r->t_ns;
        if (r->kind == OWT_EMU_REC_CMD) {
            if (lg->cmd &&
                fprintf(lg->cmd, "%" PRIu64 ",%u,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", r->step,
                        (unsigned)r->cmd.flags, r->cmd.pitch_cmd_rad[0], r->cmd.pitch_cmd_rad[1],
                        r->cmd.pitch_cmd_rad[2], r->cmd.damper_force_N[0], r->cmd.damper_force_N[1],
                        r->cmd.gen_torque_Nm) < 0)
                lg->err = lg->err ? lg->err : -errno;
            continue;
        }
        if (lg->asc) {
            /* a deferred SYNC: a comment line, as in the candump log */
            if (r->kind == OWT_EMU_REC_RX_DEFERRED) {
                if (lg->aw.started &&
                    fprintf(lg->log, "// SYNC deferred (frames lost before it)\n") < 0)
                    lg->err = lg->err ? lg->err : -errno;
                continue;
            }
            struct frame f = r->f;
            f.t_ns = t;
            if (owt_asc_write(&lg->aw, &f, 1, r->kind == OWT_EMU_REC_TX ? 'T' : 'R') < 0)
                lg->err = lg->err ? lg->err : lg->aw.err;
            continue;
        }
        char text[FRAME_TEXT_MAX];
        frame_format(text, sizeof text, &r->f);
        /* a SYNC read but not taken: a comment line, which log readers skip (docs/bus.md 4.5) */
        const char *note =
            r->kind == OWT_EMU_REC_RX_DEFERRED ? "# SYNC deferred (frames lost before it): " : "";
        if (fprintf(lg->log, "%s(%010" PRId64 ".%06" PRId64 ") %s %s\n", note, t / 1000000000,
                    (t % 1000000000) / 1000, lg->iface, text) < 0)
            lg->err = lg->err ? lg->err : -errno;
    }
}

static void *logger_main(void *arg)
{
    struct owt_emu_logger *lg = arg;
    for (;;) {
        int stopping = atomic_load(&lg->stop);
        size_t n;
        while ((n = owt_emu_log_drain(lg->e, lg->buf, DRAIN_BATCH)) > 0)
            write_recs(lg, n);
        if (stopping)
            break;
        struct timespec ts = {0, 10 * 1000 * 1000};
        nanosleep(&ts, NULL);
    }
    return NULL;
}

int owt_emu_logger_start(struct owt_emu *e, const char *path, const char *cmd_path,
                         const char *iface, struct owt_emu_logger **out, struct owt_diag *d)
{
    return owt_emu_logger_open(e, path, cmd_path, iface, OWT_OUT_FORCE, out, d);
}

int owt_emu_logger_open(struct owt_emu *e, const char *path, const char *cmd_path,
                        const char *iface, unsigned out_flags, struct owt_emu_logger **out,
                        struct owt_diag *d)
{
    return owt_emu_logger_open_header(e, path, cmd_path, iface, out_flags, NULL, out, d);
}

int owt_emu_logger_open_header(struct owt_emu *e, const char *path, const char *cmd_path,
                               const char *iface, unsigned out_flags, const char *header,
                               struct owt_emu_logger **out, struct owt_diag *d)
{
    *out = NULL;
    struct owt_emu_logger *lg = calloc(1, sizeof *lg);
    if (!lg)
        return owt_diag_set(d, OWT_E_NOMEM, path, 0, "out of memory");
    lg->e = e;
    snprintf(lg->iface, sizeof lg->iface, "%s", iface);
    /* both checked before either is created: a refused command log leaves no empty log */
    const unsigned fl = out_flags | OWT_OUT_DIRECT;
    int orc = owt_out_check(path, fl, d);
    if (orc == 0 && cmd_path)
        orc = owt_out_check(cmd_path, fl, d);
    if (orc == 0)
        orc = owt_out_open(&lg->log_out, path, fl, d);
    if (orc < 0) {
        free(lg);
        return orc;
    }
    lg->log = lg->log_out.f;
    size_t pl = strlen(path);
    lg->asc = pl >= 4 && !strcasecmp(path + pl - 4, ".asc");
    owt_asc_writer_init(&lg->aw, lg->log);
    /* the header as '#' comment lines (candump -l logs; an ASC log has its own header) */
    if (header && !lg->asc && fputs(header, lg->log) < 0)
        lg->err = -errno;
    if (cmd_path) {
        if ((orc = owt_out_open(&lg->cmd_out, cmd_path, fl, d)) < 0) {
            fclose(lg->log);
            free(lg);
            return orc;
        }
        lg->cmd = lg->cmd_out.f;
        fprintf(lg->cmd, "step,flags,pitch_cmd_rad_0,pitch_cmd_rad_1,pitch_cmd_rad_2,"
                         "damper_force_N_0,damper_force_N_1,gen_torque_Nm\n");
    }
    atomic_store(&e->log_enabled, 1);
    int rc = pthread_create(&lg->th, NULL, logger_main, lg);
    if (rc != 0) {
        atomic_store(&e->log_enabled, 0);
        fclose(lg->log);
        if (lg->cmd)
            fclose(lg->cmd);
        free(lg);
        return owt_diag_set(d, -rc, path, 0, "pthread_create: %s", strerror(rc));
    }
    *out = lg;
    return 0;
}

int owt_emu_logger_stop(struct owt_emu_logger **plg)
{
    if (!plg || !*plg)
        return 0;
    struct owt_emu_logger *lg = *plg;
    atomic_store(&lg->stop, 1);
    pthread_join(lg->th, NULL);
    atomic_store(&lg->e->log_enabled, 0);
    if (lg->asc && owt_asc_finish(&lg->aw) < 0 && !lg->err)
        lg->err = lg->aw.err;
    int err = lg->err;
    if (fclose(lg->log) != 0 && !err)
        err = -errno;
    if (lg->cmd && fclose(lg->cmd) != 0 && !err)
        err = -errno;
    free(lg);
    *plg = NULL;
    return err;
}

void owt_emu_log_enable(struct owt_emu *e, int on)
{
    atomic_store(&e->log_enabled, on ? 1 : 0);
}
