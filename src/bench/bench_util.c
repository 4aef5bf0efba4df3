/* bench_util.c: see bench_util.h. */
#include "bench_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>

int64_t bench_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static int cmp_i64(const void *a, const void *b)
{
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

/* Nearest-rank quantile of sorted v: the smallest sample with at least q*n samples <= it. */
static int64_t rank_q(const int64_t *v, size_t n, double q)
{
    size_t k = (size_t)(q * (double)n + 0.999999);
    if (k < 1)
        k = 1;
    if (k > n)
        k = n;
    return v[k - 1];
}

void bench_quantiles(int64_t *v, size_t n, struct bench_quant *q)
{
    q->n = n;
    q->median_us = q->p99_us = q->max_us = q->mean_us = 0.0;
    if (n == 0)
        return;
    qsort(v, n, sizeof v[0], cmp_i64);
    double sum = 0.0;
    for (size_t i = 0; i < n; i++)
        sum += (double)v[i];
    q->mean_us = sum / (double)n * 1e-3;
    q->median_us = (double)rank_q(v, n, 0.5) * 1e-3;
    q->p99_us = (double)rank_q(v, n, 0.99) * 1e-3;
    q->max_us = (double)v[n - 1] * 1e-3;
}

long bench_maxrss_kB(void)
{
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) != 0)
        return -1;
    return ru.ru_maxrss;
}

int bench_parse_count(const char *s, const char *what, long *out)
{
    char *end = NULL;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || !(v >= 0.0) || v > 1e12 || v != (double)(long)v) {
        fprintf(stderr, "bad %s '%s' (a non-negative whole number)\n", what, s);
        return -1;
    }
    *out = (long)v;
    return 0;
}
