/* sigcodec.c: signal <-> payload bits and raw <-> physical values (declared in dbc.h).
 *
 * Raw values are uint64 end to end: bits are moved one at a time between the payload and a
 * 64-bit integer, so a 64-bit signal never passes through a double. Float signals
 * reinterpret the raw bits (memcpy, no aliasing games). Encoding rounds to nearest and
 * saturates; the caller learns about saturation through a flag. RT-safe: no allocation,
 * at most 64 iterations per signal. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "dbc_impl.h"

/* Linear position of the MSB of a Motorola signal: bytes in order, bits 7..0 in a byte. */
static unsigned moto_msb(const struct owt_dbc_signal *s)
{
    return (s->start_bit / 8u) * 8u + (7u - s->start_bit % 8u);
}

int owt_dbc_signal_fits(const struct owt_dbc_signal *s, size_t len)
{
    return (size_t)s->last_byte < len && (size_t)s->first_byte < len;
}

int owt_dbc_get_raw(const struct owt_dbc_signal *s, const uint8_t *data, size_t len, uint64_t *raw)
{
    if (!owt_dbc_signal_fits(s, len))
        return OWT_E_RANGE;
    uint64_t v = 0;
    unsigned n = s->length_bit;
    if (s->order == OWT_DBC_INTEL) {
        for (unsigned i = 0; i < n; i++) {
            unsigned k = s->start_bit + i;
            v |= (uint64_t)((data[k >> 3] >> (k & 7u)) & 1u) << i;
        }
    } else {
        unsigned p = moto_msb(s);
        for (unsigned i = 0; i < n; i++, p++)
            v = (v << 1) | (uint64_t)((data[p >> 3] >> (7u - (p & 7u))) & 1u);
    }
    *raw = v;
    return 0;
}

int owt_dbc_put_raw(const struct owt_dbc_signal *s, uint8_t *data, size_t len, uint64_t raw)
{
    if (!owt_dbc_signal_fits(s, len))
        return OWT_E_RANGE;
    unsigned n = s->length_bit;
    if (s->order == OWT_DBC_INTEL) {
        for (unsigned i = 0; i < n; i++) {
            unsigned k = s->start_bit + i;
            uint8_t m = (uint8_t)(1u << (k & 7u));
            if ((raw >> i) & 1u)
                data[k >> 3] |= m;
            else
                data[k >> 3] &= (uint8_t)~m;
        }
    } else {
        unsigned p = moto_msb(s);
        for (unsigned i = 0; i < n; i++, p++) {
            uint8_t m = (uint8_t)(1u << (7u - (p & 7u)));
            if ((raw >> (n - 1u - i)) & 1u)
                data[p >> 3] |= m;
            else
                data[p >> 3] &= (uint8_t)~m;
        }
    }
    return 0;
}

int64_t owt_dbc_raw_signed(const struct owt_dbc_signal *s, uint64_t raw)
{
    unsigned n = s->length_bit;
    if (!s->is_signed || n >= 64)
        return (int64_t)raw;
    if (n == 0) /* no bits (a loaded DBC has 1..64; a caller's own struct may not): 1 << -1 is UB */
        return 0;
    uint64_t sign = 1ull << (n - 1u);
    raw &= (sign << 1) - 1u;
    /* two's complement sign extension without signed overflow */
    return (raw & sign) ? -(int64_t)((sign << 1) - raw) : (int64_t)raw;
}

double owt_dbc_raw_to_phys(const struct owt_dbc_signal *s, uint64_t raw)
{
    double v;
    if (s->valtype == OWT_DBC_FLOAT32) {
        uint32_t b = (uint32_t)raw;
        float f;
        memcpy(&f, &b, sizeof f);
        v = f;
    } else if (s->valtype == OWT_DBC_FLOAT64) {
        memcpy(&v, &raw, sizeof v);
    } else if (s->is_signed) {
        v = (double)owt_dbc_raw_signed(s, raw);
    } else {
        v = (double)raw;
    }
    return v * s->factor + s->offset;
}

int owt_dbc_phys_to_raw(const struct owt_dbc_signal *s, double phys, uint64_t *raw, int *saturated)
{
    int sat = 0;
    if (!isfinite(phys))
        return OWT_E_RANGE;
    if (s->max > s->min) {
        if (phys > s->max) {
            phys = s->max;
            sat = 1;
        } else if (phys < s->min) {
            phys = s->min;
            sat = 1;
        }
    }
    double v = s->factor != 0.0 ? (phys - s->offset) / s->factor : 0.0;
    unsigned n = s->length_bit;
    uint64_t r;
    if (s->valtype == OWT_DBC_FLOAT32) {
        if (!isfinite(v) || fabs(v) > FLT_MAX) {
            v = v > 0 ? FLT_MAX : -FLT_MAX;
            sat = 1;
        }
        float f = (float)v;
        uint32_t b;
        memcpy(&b, &f, sizeof b);
        r = b;
    } else if (s->valtype == OWT_DBC_FLOAT64) {
        if (!isfinite(v)) {
            v = v > 0 ? DBL_MAX : -DBL_MAX;
            sat = 1;
        }
        memcpy(&r, &v, sizeof r);
    } else {
        v = round(v);
        /* powers of two are exact in a double, so these bounds hold for every length */
        if (s->is_signed) {
            double lim = ldexp(1.0, (int)n - 1);
            int64_t hi = (int64_t)((n >= 64 ? (uint64_t)INT64_MAX : (1ull << (n - 1u)) - 1u));
            int64_t lo = -hi - 1;
            int64_t x;
            if (!(v < lim)) {
                x = hi;
                sat = 1;
            } else if (v < -lim) {
                x = lo;
                sat = 1;
            } else {
                x = (int64_t)v;
            }
            r = n >= 64 ? (uint64_t)x : (uint64_t)x & ((1ull << n) - 1u);
        } else {
            double lim = ldexp(1.0, (int)n);
            uint64_t hi = n >= 64 ? UINT64_MAX : (1ull << n) - 1u;
            if (!(v < lim)) {
                r = hi;
                sat = 1;
            } else if (v < 0) {
                r = 0;
                sat = 1;
            } else {
                r = (uint64_t)v;
            }
        }
    }
    *raw = r;
    if (saturated)
        *saturated = sat;
    return 0;
}

int owt_dbc_signal_active(const struct owt_dbc_message *m, const struct owt_dbc_signal *s,
                          const uint8_t *data, size_t len)
{
    /* iterate up the multiplexer chain; load checked that it ends within n_signals steps */
    for (size_t steps = 0; s->mux_parent >= 0 && steps <= m->n_signals; steps++) {
        const struct owt_dbc_signal *p = &m->signals[s->mux_parent];
        uint64_t raw;
        if (owt_dbc_get_raw(p, data, len, &raw))
            return 0;
        int ok = 0;
        for (size_t i = 0; i < s->n_mux_ranges && !ok; i++)
            ok = raw >= s->mux_ranges[i].lo && raw <= s->mux_ranges[i].hi;
        if (!ok)
            return 0;
        s = p;
    }
    return 1;
}

int owt_dbc_decode(const struct owt_dbc_message *m, const struct owt_dbc_signal *s,
                   const uint8_t *data, size_t len, double *phys)
{
    uint64_t raw;
    int rc = owt_dbc_get_raw(s, data, len, &raw);
    if (rc)
        return rc;
    if (!owt_dbc_signal_active(m, s, data, len))
        return OWT_E_NOTFOUND;
    *phys = owt_dbc_raw_to_phys(s, raw);
    return 0;
}

int owt_dbc_encode(const struct owt_dbc_signal *s, uint8_t *data, size_t len, double phys,
                   int *saturated)
{
    uint64_t raw;
    if (!owt_dbc_signal_fits(s, len))
        return OWT_E_RANGE;
    int rc = owt_dbc_phys_to_raw(s, phys, &raw, saturated);
    if (rc)
        return rc;
    return owt_dbc_put_raw(s, data, len, raw);
}
