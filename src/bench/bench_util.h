/* bench_util.h: what the benchmark programs share: a monotonic clock, exact quantiles of a
 * sample array (sorted after the run, never inside the timed loop), peak RSS, and one
 * machine-readable result line per measurement ("bench KEY=VALUE ..."), which tools/bench
 * collects into its table. Benchmark programs are not library code: they print. */
#ifndef OWT_BENCH_UTIL_H
#define OWT_BENCH_UTIL_H

#include <stddef.h>
#include <stdint.h>

int64_t bench_now_ns(void); /* CLOCK_MONOTONIC */

struct bench_quant {
    double median_us, p99_us, max_us, mean_us;
    size_t n;
};
/* Sorts v (n samples, ns) in place and fills q. */
void bench_quantiles(int64_t *v, size_t n, struct bench_quant *q);

long bench_maxrss_kB(void); /* getrusage(RUSAGE_SELF) ru_maxrss */

/* Parse a positive count ("1000", "1e6"); 0 on success, -1 with a message otherwise. */
int bench_parse_count(const char *s, const char *what, long *out);

#endif
