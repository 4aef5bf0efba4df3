/* discon.c: the avrSWAP binding of a Bladed-interface controller library (owt/discon.h,
 * records in docs/controllers.md). */
#include <dlfcn.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "owt/discon.h"

typedef void (*discon_fn)(float *avrSWAP, int *aviFAIL, char *accINFILE, char *avcOUTNAME,
                          char *avcMSG);

struct owt_discon {
    void *dl;
    discon_fn fn;
    struct owt_discon_params p;
    float swap[OWT_DISCON_SWAP_LEN];
    char infile[OWT_DISCON_PATH_LEN];
    char outname[OWT_DISCON_PATH_LEN];
    char msg[OWT_DISCON_MSG_LEN];
    size_t infile_len, outname_len;
    unsigned long long calls;
    int failed;   /* aviFAIL < 0 seen: no further call */
    int finished; /* the last call (status -1) was made */
};

/* record r (1-based) */
static void rec(struct owt_discon *h, int r, double v)
{
    h->swap[r - 1] = (float)v;
}

void owt_discon_params_default(struct owt_discon_params *p)
{
    const double deg = acos(-1.0) / 180.0;
    p->dt_s = 0.01;
    p->pitch_min_rad = -4.0 * deg;
    p->pitch_max_rad = 90.0 * deg;
    p->pitch_rate_min_radps = -2.0 * deg;
    p->pitch_rate_max_radps = 2.0 * deg;
    p->individual_pitch = 1;
    p->gen_efficiency = 1.0;
}

int owt_discon_open(const char *lib_path, const char *infile, const char *outname,
                    const struct owt_discon_params *p, struct owt_discon **out, struct owt_diag *d)
{
    *out = NULL;
    if (!(p->dt_s > 0) || !isfinite(p->dt_s) || !(p->gen_efficiency > 0))
        return owt_diag_set(d, OWT_E_RANGE, lib_path, 0,
                            "controller step %g s or efficiency %g out of range", p->dt_s,
                            p->gen_efficiency);
    if (!outname)
        outname = "owt";
    if (!infile || strlen(infile) >= OWT_DISCON_PATH_LEN || strlen(outname) >= OWT_DISCON_PATH_LEN)
        return owt_diag_set(d, OWT_E_RANGE, lib_path, 0, "parameter file name missing or too long");
    char path[OWT_DISCON_PATH_LEN + 2];
    if (strlen(lib_path) >= OWT_DISCON_PATH_LEN)
        return owt_diag_set(d, OWT_E_RANGE, "", 0, "library path too long");
    /* never searched for on LD_LIBRARY_PATH: a bare name is in the working directory */
    strcpy(path, strchr(lib_path, '/') ? "" : "./");
    strcat(path, lib_path);
    struct owt_discon *h = calloc(1, sizeof *h);
    if (!h)
        return OWT_E_NOMEM;
    h->dl = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h->dl) {
        const char *e = dlerror();
        owt_diag_set(d, OWT_E_CONFIG, lib_path, 0, "cannot load the controller library: %s",
                     e ? e : "unknown error");
        free(h);
        return OWT_E_CONFIG;
    }
    dlerror();
    void *sym = dlsym(h->dl, "DISCON");
    if (!sym) {
        /* a Fortran library built without BIND(C, NAME='DISCON') */
        sym = dlsym(h->dl, "discon_");
    }
    if (!sym) {
        owt_diag_set(d, OWT_E_CONFIG, lib_path, 0, "the library has no DISCON symbol");
        dlclose(h->dl);
        free(h);
        return OWT_E_CONFIG;
    }
    /* POSIX: a function pointer converts through the object pointer dlsym returns */
    memcpy(&h->fn, &sym, sizeof h->fn);
    h->p = *p;
    strcpy(h->infile, infile);
    strcpy(h->outname, outname);
    h->infile_len = strlen(h->infile);
    h->outname_len = strlen(h->outname);
    *out = h;
    return 0;
}

void owt_discon_close(struct owt_discon **hp)
{
    if (!hp || !*hp)
        return;
    if ((*hp)->dl)
        dlclose((*hp)->dl);
    free(*hp);
    *hp = NULL;
}

/* Every record the host supplies, before each call (the library may overwrite any). */
static void fill(struct owt_discon *h, int status, const struct owt_discon_in *in)
{
    const struct owt_discon_params *p = &h->p;
    memset(h->swap, 0, sizeof h->swap);
    rec(h, 1, status);
    rec(h, 2, in->t_s);
    rec(h, 3, p->dt_s);
    rec(h, 4, in->pitch_rad[0]);
    rec(h, 5, p->pitch_min_rad);
    rec(h, 6, p->pitch_min_rad);
    rec(h, 7, p->pitch_max_rad);
    rec(h, 8, p->pitch_rate_min_radps);
    rec(h, 9, p->pitch_rate_max_radps);
    rec(h, 10, 0); /* pitch actuator: position demand */
    rec(h, 14, in->power_mech_W);
    rec(h, 15, in->power_elec_W);
    rec(h, 20, in->gen_speed_radps);
    rec(h, 21, in->rotor_speed_radps);
    rec(h, 23, in->gen_torque_Nm);
    rec(h, 24, in->yaw_error_rad);
    rec(h, 27, in->hub_wind_mps);
    rec(h, 28, p->individual_pitch ? 1 : 0);
    rec(h, 29, 0); /* yaw control: rate demand */
    for (int j = 0; j < 3; j++) {
        rec(h, 30 + j, in->root_moop_Nm[j]);
        rec(h, 69 + j, in->root_mip_Nm[j]);
    }
    rec(h, 33, in->pitch_rad[1]);
    rec(h, 34, in->pitch_rad[2]);
    rec(h, 37, in->nacelle_yaw_rad);
    rec(h, 49, OWT_DISCON_MSG_LEN);
    rec(h, 50, (double)h->infile_len); /* without the NUL: see owt/discon.h */
    rec(h, 51, (double)h->outname_len);
    rec(h, 53, in->accel_fa_mps2);
    rec(h, 54, in->accel_ss_mps2);
    rec(h, 60, in->azimuth_rad);
    rec(h, 61, 3);
    rec(h, 129, OWT_DISCON_SWAP_LEN);
}

static int call(struct owt_discon *h, int status, const struct owt_discon_in *in,
                struct owt_discon_out *out)
{
    if (h->failed || h->finished)
        return OWT_E_CONTROLLER;
    fill(h, status, in);
    memset(h->msg, 0, sizeof h->msg);
    int fail = 0;
    h->fn(h->swap, &fail, h->infile, h->outname, h->msg);
    h->calls++;
    h->msg[OWT_DISCON_MSG_LEN - 1] = 0;
    /* Fortran libraries pad with blanks: trim them */
    size_t n = strlen(h->msg);
    while (n > 0 && (h->msg[n - 1] == ' ' || h->msg[n - 1] == '\n' || h->msg[n - 1] == '\r'))
        h->msg[--n] = 0;
    out->fail = fail;
    memcpy(out->msg, h->msg, n + 1);
    if (fail < 0) {
        h->failed = 1;
        return OWT_E_CONTROLLER;
    }
    return 0;
}

int owt_discon_step(struct owt_discon *h, const struct owt_discon_in *in,
                    struct owt_discon_out *out)
{
    int rc = call(h, h->calls == 0 ? 0 : 1, in, out);
    if (rc)
        return rc;
    double pc[3];
    if (h->p.individual_pitch)
        for (int j = 0; j < 3; j++)
            pc[j] = h->swap[42 - 1 + j];
    else
        pc[0] = pc[1] = pc[2] = h->swap[45 - 1];
    const double tq = h->swap[47 - 1], yr = h->swap[48 - 1];
    if (!isfinite(pc[0]) || !isfinite(pc[1]) || !isfinite(pc[2]) || !isfinite(tq) || !isfinite(yr))
        return OWT_E_RANGE;
    memcpy(out->pitch_cmd_rad, pc, sizeof pc);
    out->gen_torque_Nm = tq;
    out->yaw_rate_radps = yr;
    return 0;
}

int owt_discon_finish(struct owt_discon *h, const struct owt_discon_in *in,
                      struct owt_discon_out *out)
{
    if (h->calls == 0 || h->failed || h->finished)
        return 0;
    int rc = call(h, -1, in, out);
    h->finished = 1;
    return rc;
}

unsigned long long owt_discon_calls(const struct owt_discon *h)
{
    return h->calls;
}

double owt_discon_record(const struct owt_discon *h, int record)
{
    if (record < 1 || record > OWT_DISCON_SWAP_LEN)
        return 0;
    return h->swap[record - 1];
}
