/* bus_probe.c: a small test program that drives the project's SocketCAN backend from shell
 * scripts, so that can-utils (candump, cansend) can act as the independent peer.
 *
 *   owt_bus_probe open IFACE [--fd]                      open, report, close
 *   owt_bus_probe send IFACE [--fd] FRAME...             send candump-text frames
 *   owt_bus_probe recv IFACE COUNT [--fd] [--ready FILE] [--timeout-ms T]
 *                                                        print COUNT frames, candump text
 * Exit: 0 ok, 1 failure (message on stderr), 2 usage. */
#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "owt/bus.h"

static int usage(void)
{
    fprintf(stderr, "usage: owt_bus_probe open|send|recv IFACE ... (see source)\n");
    return 2;
}

static int do_open(const char *ifname, int fd, struct owt_bus **b)
{
    struct owt_bus_opts o = {.fd = fd};
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_bus_open("socketcan", ifname, &o, b, &d);
    if (rc < 0)
        fprintf(stderr, "owt_bus_probe: %s: %s\n", d.msg[0] ? d.msg : owt_strerror(rc),
                owt_strerror(rc));
    return rc;
}

int main(int argc, char **argv)
{
    if (argc < 3)
        return usage();
    const char *cmd = argv[1], *ifname = argv[2], *ready = NULL;
    int fd = 0, timeout_ms = 10000;
    long count = 0;
    int first = 3;
    if (!strcmp(cmd, "recv")) {
        if (argc < 4)
            return usage();
        char *end;
        count = strtol(argv[3], &end, 10);
        if (*end || count < 0)
            return usage();
        first = 4;
    }
    int nframes = 0;
    char **frames = argv + first;
    for (int i = first; i < argc; i++) {
        if (!strcmp(argv[i], "--fd")) {
            fd = 1;
        } else if (!strcmp(argv[i], "--ready") && i + 1 < argc) {
            ready = argv[++i];
        } else if (!strcmp(argv[i], "--timeout-ms") && i + 1 < argc) {
            timeout_ms = (int)strtol(argv[++i], NULL, 10);
        } else {
            frames[nframes++] = argv[i];
        }
    }
    struct owt_bus *b;
    if (do_open(ifname, fd, &b) < 0)
        return 1;
    int status = 0;
    if (!strcmp(cmd, "send")) {
        for (int i = 0; i < nframes; i++) {
            struct frame f;
            if (frame_parse(frames[i], &f) == 0) {
                fprintf(stderr, "owt_bus_probe: not a frame: '%s'\n", frames[i]);
                status = 2;
                break;
            }
            int rc = owt_bus_send(b, &f);
            if (rc < 0) {
                fprintf(stderr, "owt_bus_probe: send %s: %s\n", frames[i], owt_strerror(rc));
                status = 1;
                break;
            }
        }
    } else if (!strcmp(cmd, "recv")) {
        if (ready) {
            FILE *r = fopen(ready, "w");
            if (r)
                fclose(r);
        }
        struct pollfd p = {.fd = owt_bus_pollfd(b), .events = POLLIN};
        for (long got = 0; got < count;) {
            struct frame f;
            int rc = owt_bus_recv(b, &f);
            if (rc == -EAGAIN) {
                int n = poll(&p, 1, timeout_ms);
                if (n == 0) {
                    fprintf(stderr, "owt_bus_probe: timeout after %ld of %ld frames\n", got, count);
                    status = 1;
                    break;
                }
                continue;
            }
            if (rc < 0) {
                fprintf(stderr, "owt_bus_probe: recv: %s\n", owt_strerror(rc));
                status = 1;
                break;
            }
            char text[FRAME_TEXT_MAX];
            frame_format(text, sizeof text, &f);
            printf("%s\n", text);
            fflush(stdout);
            got++;
        }
    } else if (strcmp(cmd, "open")) {
        status = usage();
    }
    const struct owt_bus_stats *s = owt_bus_stats(b);
    fprintf(stderr, "owt_bus_probe: tx %llu rx %llu tx_full %llu rx_bad %llu\n",
            (unsigned long long)s->tx_frames, (unsigned long long)s->rx_frames,
            (unsigned long long)s->tx_full, (unsigned long long)s->rx_bad);
    owt_bus_close(&b);
    return status;
}
