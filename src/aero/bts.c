/* bts.c: TurbSim full-field binary files (.bts), the format of TurbSim v1/v2
 * (B. J. Jonkman, TurbSim User's Guide, NREL/TP-5000-63106, and OpenFAST InflowWind's
 * reader): little-endian
 *   int16 ID (7 = not periodic, 8 = periodic); int32 nz, ny, ntwr, nt;
 *   float32 dz, dy, dt, u_hub, z_hub, z_bottom;
 *   float32 slope_u, offset_u, slope_v, offset_v, slope_w, offset_w;
 *   int32 nchar; nchar bytes of description;
 *   per time step: nz * ny grid points (y fastest) of 3 int16 (u, v, w), then ntwr tower
 *   points of 3 int16; velocity = (int16 - offset) / slope.
 * The writer picks slope and offset per component from its range, as TurbSim does
 * (int16 range -32768 .. 32767 over [min, max]), so values round to (max-min)/65535. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>

#include "owt/wind.h"
#include "wind_impl.h"

static void put16(unsigned char *b, int16_t v)
{
    uint16_t u = (uint16_t)v;
    b[0] = (unsigned char)(u & 0xff);
    b[1] = (unsigned char)(u >> 8);
}
static void put32(unsigned char *b, uint32_t u)
{
    for (int i = 0; i < 4; i++)
        b[i] = (unsigned char)((u >> (8 * i)) & 0xff);
}
static void putf(unsigned char *b, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    put32(b, u);
}
static int16_t get16(const unsigned char *b)
{
    return (int16_t)(uint16_t)(b[0] | (b[1] << 8));
}
static uint32_t get32(const unsigned char *b)
{
    return (uint32_t)b[0] | ((uint32_t)b[1] << 8) | ((uint32_t)b[2] << 16) | ((uint32_t)b[3] << 24);
}
static float getf(const unsigned char *b)
{
    uint32_t u = get32(b);
    float f;
    memcpy(&f, &u, 4);
    return f;
}

int owt_wind_write_bts(const struct owt_wind *w, const char *path, const char *description)
{
    if (w->kind != OWT_WIND_GRID)
        return OWT_E_UNSUPPORTED;
    const size_t npt = w->ny * w->nz, nv = w->nt * npt;
    float slope[3], off[3];
    for (int k = 0; k < 3; k++) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < nv; i++) {
            double v = w->vel_mps[i * WIND_POINT_FLOATS + (size_t)k];
            lo = fmin(lo, v);
            hi = fmax(hi, v);
        }
        if (!isfinite(lo) || !isfinite(hi))
            return OWT_E_RANGE;
        /* TurbSim: slope = 65535 / (max - min), offset = -32768 - slope * min */
        slope[k] = hi > lo ? (float)(65535.0 / (hi - lo)) : 1.0f;
        off[k] = (float)(-32768.0 - (double)slope[k] * lo);
    }
    const char *desc = description ? description : "";
    size_t nch = strlen(desc);
    if (nch > 4096)
        nch = 4096;
    FILE *f = fopen(path, "wb");
    if (!f)
        return -errno;
    unsigned char h[70];
    put16(h, w->periodic ? 8 : 7); /* TurbSim WrBinTURBSIM: 7 = not periodic, 8 = periodic */
    put32(h + 2, (uint32_t)w->nz);
    put32(h + 6, (uint32_t)w->ny);
    put32(h + 10, 0);
    put32(h + 14, (uint32_t)w->nt);
    putf(h + 18, (float)w->dz_m);
    putf(h + 22, (float)w->dy_m);
    putf(h + 26, (float)w->dt_s);
    putf(h + 30, (float)w->hub_speed_mps);
    putf(h + 34, (float)w->hub_height_m);
    putf(h + 38, (float)w->z0_m);
    for (int k = 0; k < 3; k++) {
        putf(h + 42 + 8 * k, slope[k]);
        putf(h + 46 + 8 * k, off[k]);
    }
    put32(h + 66, (uint32_t)nch);
    int rc = 0;
    if (fwrite(h, 1, sizeof h, f) != sizeof h || fwrite(desc, 1, nch, f) != nch)
        rc = -EIO;
    unsigned char buf[6 * 256];
    size_t nb = 0;
    for (size_t i = 0; i < nv && !rc; i++) {
        for (int k = 0; k < 3; k++) {
            double q = nearbyint((double)w->vel_mps[i * WIND_POINT_FLOATS + (size_t)k] * slope[k] +
                                 off[k]);
            q = fmin(fmax(q, -32768.0), 32767.0);
            put16(buf + nb, (int16_t)q);
            nb += 2;
        }
        if (nb == sizeof buf || i + 1 == nv) {
            if (fwrite(buf, 1, nb, f) != nb)
                rc = -EIO;
            nb = 0;
        }
    }
    if (fclose(f) != 0 && !rc)
        rc = -errno;
    return rc;
}

int owt_wind_read_bts(const char *path, double hub_height_m_override, struct owt_wind **out,
                      struct owt_diag *d)
{
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f)
        return owt_diag_set(d, -errno, path, 0, "cannot open: %s", strerror(errno));
    unsigned char h[70];
    struct owt_wind *w = NULL;
    unsigned char *buf = NULL;
    int rc = 0;
    if (fread(h, 1, sizeof h, f) != sizeof h) {
        rc = owt_diag_set(d, OWT_E_PARSE, path, 0, "short header");
        goto done;
    }
    int id = get16(h);
    uint32_t nz = get32(h + 2), ny = get32(h + 6), ntwr = get32(h + 10), nt = get32(h + 14);
    float dz = getf(h + 18), dy = getf(h + 22), dt = getf(h + 26), uh = getf(h + 30),
          zh = getf(h + 34), zb = getf(h + 38);
    float slope[3], off[3];
    for (int k = 0; k < 3; k++) {
        slope[k] = getf(h + 42 + 8 * k);
        off[k] = getf(h + 46 + 8 * k);
    }
    uint32_t nch = get32(h + 66);
    if (id != 7 && id != 8) {
        rc = owt_diag_set(d, OWT_E_PARSE, path, 0,
                          "header ID %d: not a TurbSim full field (7 or 8)", id);
        goto done;
    }
    if (nz < 1 || ny < 1 || nt < 1 || nz > 10000 || ny > 10000 || ntwr > 10000 || nt > 100000000u ||
        (uint64_t)nz * ny * nt > 400000000u) {
        rc = owt_diag_set(d, OWT_E_PARSE, path, 0, "implausible sizes nz=%u ny=%u ntwr=%u nt=%u",
                          nz, ny, ntwr, nt);
        goto done;
    }
    if (!(dt > 0.0f) || !isfinite(dz) || !isfinite(dy) || !isfinite(uh) || !isfinite(zh) ||
        !isfinite(zb) || (nz > 1 && !(dz > 0.0f)) || (ny > 1 && !(dy > 0.0f))) {
        rc = owt_diag_set(d, OWT_E_PARSE, path, 0, "bad grid spacing or hub values");
        goto done;
    }
    for (int k = 0; k < 3; k++)
        if (!isfinite(slope[k]) || slope[k] == 0.0f || !isfinite(off[k])) {
            rc = owt_diag_set(d, OWT_E_PARSE, path, 0, "bad scaling of component %d", k + 1);
            goto done;
        }
    if (nch > 1u << 20 || fseek(f, (long)nch, SEEK_CUR) != 0) {
        rc = owt_diag_set(d, OWT_E_PARSE, path, 0, "bad description length %u", nch);
        goto done;
    }
    if ((rc = wind_grid_alloc(nt, ny, nz, &w))) {
        rc = owt_diag_set(d, rc, path, 0, "cannot allocate the field");
        goto done;
    }
    w->periodic = id == 8;
    w->dt_s = dt;
    w->dy_m = dy;
    w->dz_m = dz;
    w->y0_m = -0.5 * (double)(ny - 1) * dy;
    w->z0_m = zb;
    w->hub_speed_mps = uh;
    w->hub_height_m = hub_height_m_override > 0.0 ? hub_height_m_override : zh;
    const size_t rec = ((size_t)ny * nz + ntwr) * 6;
    buf = malloc(rec);
    if (!buf) {
        rc = OWT_E_NOMEM;
        goto done;
    }
    for (size_t it = 0; it < nt; it++) {
        if (fread(buf, 1, rec, f) != rec) {
            rc = owt_diag_set(d, OWT_E_PARSE, path, 0, "truncated at time step %zu of %u", it, nt);
            goto done;
        }
        float *dst = w->vel_mps + it * (size_t)ny * nz * WIND_POINT_FLOATS;
        for (size_t i = 0; i < (size_t)ny * nz * 3; i++)
            dst[i / 3 * WIND_POINT_FLOATS + i % 3] =
                (float)(((double)get16(buf + 2 * i) - off[i % 3]) / slope[i % 3]);
    }
    wind_grid_finish(w);
done:
    free(buf);
    fclose(f);
    if (rc)
        owt_wind_free(&w);
    *out = w;
    return rc;
}
