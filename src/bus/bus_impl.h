/* bus_impl.h: private to src/bus and its tests: the backend tables and the syscall table
 * of the socketcan backend, which tests replace to inject EAGAIN, ENOBUFS, ENETDOWN and
 * short writes (SQLite's aSyscall idea, STYLE 3a.5). */
#ifndef OWT_BUS_IMPL_H
#define OWT_BUS_IMPL_H

#include <stddef.h>
#include <sys/socket.h>
#include <sys/types.h>

#include "owt/bus.h"

struct mmsghdr; /* <sys/socket.h> with _GNU_SOURCE (bus_socketcan.c) */
struct timespec;

extern const struct owt_bus_ops owt_bus_socketcan_ops;
extern const struct owt_bus_ops owt_bus_loop_ops;

/* Each entry has the libc signature (ioctl narrowed to one pointer argument). Return and
 * errno conventions are libc's: -1 and errno set on failure. */
struct owt_bus_sys_ops {
    int (*socket)(int domain, int type, int protocol);
    int (*setsockopt)(int fd, int level, int name, const void *val, socklen_t len);
    int (*getsockopt)(int fd, int level, int name, void *val, socklen_t *len); /* may be NULL */
    int (*ioctl)(int fd, unsigned long req, void *arg);
    int (*bind)(int fd, const struct sockaddr *addr, socklen_t len);
    ssize_t (*write)(int fd, const void *buf, size_t n);
    ssize_t (*recvmsg)(int fd, struct msghdr *msg, int flags);
    int (*close)(int fd);
    /* may be NULL: then one write per frame sent and one recvmsg per frame read */
    int (*sendmmsg)(int fd, struct mmsghdr *v, unsigned int n, int flags);
    int (*recvmmsg)(int fd, struct mmsghdr *v, unsigned int n, int flags, struct timespec *t);
};
extern const struct owt_bus_sys_ops owt_bus_sys_real;

/* 1 when f passes filter set (n == 0 passes everything). */
int owt_bus_filter_match(const struct owt_bus_filter *flt, size_t n, const struct frame *f);

#endif
