/* pingpong.c: the bare round-trip limit of a CAN interface, the reference for lock-step.
 *
 *   owt-bench-pingpong [-i IFACE] [-n ROUNDS] [-w WARMUP] [--len BYTES]
 *                      [--sync-frames J] [--answer-frames K]
 *
 * Two processes on raw CAN_RAW sockets (minimal socket code of its own, on purpose: it is
 * the reference, not a user of owt_bus): the pinger writes one SYNC frame (id 0x080, the
 * CANopen SYNC id, payload = round number), the ponger, which receives only 0x080, answers
 * with one frame (id 0x081, same payload); the pinger blocks until the answer with its
 * round number arrives, then sends the next SYNC. Each round trip is timed with
 * CLOCK_MONOTONIC. This is what a lock-step exchange costs with no model, no DBC and no
 * decoding: two writes, two wake-ups, two reads.
 *
 * --sync-frames J / --answer-frames K (default 1 / 1): the pinger writes J frames per round
 * (the last is the SYNC), the ponger answers the SYNC with K frames and the round ends with
 * the K-th. With J and K set to a lock-step exchange's frame counts (commands + SYNC one
 * way, the emulator's sensor frames the other) this is the bare cost of that traffic.
 *
 * Prints one line:
 *   bench pingpong iface=vcan0 rounds=N sync_frames=J answer_frames=K elapsed_s=..
 *         rt_per_s=.. rtt_median_us=.. rtt_p99_us=.. rtt_max_us=.. maxrss_kB=..
 * Exit 0; 1 on a socket error or when an answer does not come within 2 s. */
#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench_util.h"

#define SYNC_ID 0x080u
#define ANSWER_ID 0x081u
#define STOP_MARK 0xFFFFFFFFu

static int open_raw(const char *iface, canid_t accept_id)
{
    int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (s < 0) {
        fprintf(stderr, "pingpong: socket(PF_CAN): %s\n", strerror(errno));
        return -1;
    }
    struct can_filter flt = {.can_id = accept_id,
                             .can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
    if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, &flt, sizeof flt) != 0) {
        fprintf(stderr, "pingpong: CAN_RAW_FILTER: %s\n", strerror(errno));
        close(s);
        return -1;
    }
    struct timeval tv = {.tv_sec = 2, .tv_usec = 0};
    (void)setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    unsigned idx = if_nametoindex(iface);
    if (idx == 0) {
        fprintf(stderr, "pingpong: no interface '%s': %s\n", iface, strerror(errno));
        close(s);
        return -1;
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)idx;
    if (bind(s, (struct sockaddr *)&addr, sizeof addr) != 0) {
        fprintf(stderr, "pingpong: bind %s: %s\n", iface, strerror(errno));
        close(s);
        return -1;
    }
    return s;
}

static void put_u32(uint8_t *d, uint32_t v)
{
    d[0] = (uint8_t)v;
    d[1] = (uint8_t)(v >> 8);
    d[2] = (uint8_t)(v >> 16);
    d[3] = (uint8_t)(v >> 24);
}

static uint32_t get_u32(const uint8_t *d)
{
    return (uint32_t)d[0] | (uint32_t)d[1] << 8 | (uint32_t)d[2] << 16 | (uint32_t)d[3] << 24;
}

static long g_sync_frames = 1, g_answer_frames = 1;

/* The answering process: answer every SYNC (byte 4 = J-1) with K frames until the stop mark. */
static int ponger(const char *iface, int ready_fd)
{
    int s = open_raw(iface, SYNC_ID);
    char c = s >= 0 ? 'y' : 'n';
    if (write(ready_fd, &c, 1) != 1 || s < 0)
        return 1;
    close(ready_fd);
    struct timeval tv = {.tv_sec = 30, .tv_usec = 0}; /* the pinger may be slow to start */
    (void)setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    for (;;) {
        struct can_frame f;
        ssize_t r = read(s, &f, sizeof f);
        if (r < 0 && errno == EINTR)
            continue;
        if (r != (ssize_t)sizeof f) {
            fprintf(stderr, "pingpong: ponger read: %s\n", r < 0 ? strerror(errno) : "short");
            close(s);
            return 1;
        }
        uint32_t round = get_u32(f.data);
        if (round != STOP_MARK && f.data[4] != (uint8_t)(g_sync_frames - 1))
            continue; /* not yet the SYNC of this round */
        f.can_id = ANSWER_ID;
        long k_end = round == STOP_MARK ? 1 : g_answer_frames;
        for (long k = 0; k < k_end; k++) {
            f.data[4] = (uint8_t)k;
            if (write(s, &f, sizeof f) != (ssize_t)sizeof f) {
                fprintf(stderr, "pingpong: ponger write: %s\n", strerror(errno));
                close(s);
                return 1;
            }
        }
        if (round == STOP_MARK)
            break;
    }
    close(s);
    return 0;
}

static int one_round(int s, uint32_t round, uint8_t len)
{
    struct can_frame f;
    memset(&f, 0, sizeof f);
    f.can_id = SYNC_ID;
    f.len = len;
    put_u32(f.data, round);
    long j_end = round == STOP_MARK ? 1 : g_sync_frames;
    for (long j = 0; j < j_end; j++) {
        f.data[4] = (uint8_t)(round == STOP_MARK ? 0 : j);
        if (write(s, &f, sizeof f) != (ssize_t)sizeof f) {
            fprintf(stderr, "pingpong: write: %s\n", strerror(errno));
            return -1;
        }
    }
    uint8_t last = (uint8_t)(round == STOP_MARK ? 0 : g_answer_frames - 1);
    for (;;) {
        ssize_t r = read(s, &f, sizeof f);
        if (r < 0 && errno == EINTR)
            continue;
        if (r != (ssize_t)sizeof f) {
            fprintf(stderr, "pingpong: no answer to round %u: %s\n", round,
                    r < 0 ? strerror(errno) : "short read");
            return -1;
        }
        if (get_u32(f.data) == round && f.data[4] == last)
            return 0;
    }
}

static void usage(void)
{
    fprintf(stderr, "usage: owt-bench-pingpong [-i IFACE] [-n ROUNDS] [-w WARMUP] [--len BYTES]\n"
                    "                          [--sync-frames J] [--answer-frames K]\n");
}

int main(int argc, char **argv)
{
    const char *iface = "vcan0";
    long rounds = 20000, warmup = 200, len = 8;
    for (int i = 1; i < argc; i += 2) { /* every option takes a value */
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage();
            return 0;
        }
        if (!v) {
            usage();
            return 2;
        }
        if (!strcmp(a, "-i"))
            iface = v;
        else if (!strcmp(a, "-n")) {
            if (bench_parse_count(v, "round count", &rounds) || rounds < 1)
                return 2;
        } else if (!strcmp(a, "-w")) {
            if (bench_parse_count(v, "warm-up count", &warmup))
                return 2;
        } else if (!strcmp(a, "--len")) {
            if (bench_parse_count(v, "length", &len) || len < 5 || len > 8)
                return 2;
        } else if (!strcmp(a, "--sync-frames")) {
            if (bench_parse_count(v, "frame count", &g_sync_frames) || g_sync_frames < 1 ||
                g_sync_frames > 255)
                return 2;
        } else if (!strcmp(a, "--answer-frames")) {
            if (bench_parse_count(v, "frame count", &g_answer_frames) || g_answer_frames < 1 ||
                g_answer_frames > 255)
                return 2;
        } else {
            usage();
            return 2;
        }
    }
    int64_t *rtt = malloc((size_t)rounds * sizeof *rtt);
    int pfd[2];
    if (!rtt || pipe(pfd) != 0) {
        fprintf(stderr, "pingpong: out of memory or pipe\n");
        free(rtt);
        return 1;
    }
    pid_t pid = fork();
    if (pid < 0) {
        fprintf(stderr, "pingpong: fork: %s\n", strerror(errno));
        free(rtt);
        return 1;
    }
    if (pid == 0) {
        close(pfd[0]);
        _exit(ponger(iface, pfd[1]));
    }
    close(pfd[1]);
    char c = 0;
    int rc = 1;
    int s = -1;
    if (read(pfd[0], &c, 1) != 1 || c != 'y') {
        fprintf(stderr, "pingpong: the answering process did not start\n");
        goto out;
    }
    s = open_raw(iface, ANSWER_ID);
    if (s < 0)
        goto out;
    for (long k = 0; k < warmup; k++)
        if (one_round(s, (uint32_t)k, (uint8_t)len) != 0)
            goto out;
    int64_t t0 = bench_now_ns();
    for (long k = 0; k < rounds; k++) {
        int64_t a = bench_now_ns();
        if (one_round(s, (uint32_t)(warmup + k), (uint8_t)len) != 0)
            goto out;
        rtt[k] = bench_now_ns() - a;
    }
    int64_t t1 = bench_now_ns();
    (void)one_round(s, STOP_MARK, (uint8_t)len);
    struct bench_quant q;
    bench_quantiles(rtt, (size_t)rounds, &q);
    double el_s = (double)(t1 - t0) * 1e-9;
    printf("bench pingpong iface=%s rounds=%ld sync_frames=%ld answer_frames=%ld elapsed_s=%.4f "
           "rt_per_s=%.1f rtt_median_us=%.2f rtt_p99_us=%.2f rtt_max_us=%.2f maxrss_kB=%ld\n",
           iface, rounds, g_sync_frames, g_answer_frames, el_s, (double)rounds / el_s, q.median_us,
           q.p99_us, q.max_us, bench_maxrss_kB());
    rc = 0;
out:
    if (s >= 0)
        close(s);
    if (rc != 0)
        kill(pid, SIGTERM);
    int st = 0;
    (void)waitpid(pid, &st, 0);
    if (rc == 0 && !(WIFEXITED(st) && WEXITSTATUS(st) == 0)) {
        fprintf(stderr, "pingpong: the answering process failed\n");
        rc = 1;
    }
    free(rtt);
    return rc;
}
