/* cmd_wind.c: `owt-hil wind`: generate an IEC 61400-1 turbulent wind field (Kaimal spectra,
 * exponential coherence, Veers' method) and write it as a TurbSim full-field .bts file that
 * OpenFAST's InflowWind, TurbSim tools and owt-hil itself can read. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "owt/err.h"
#include "owt/out.h"
#include "owt/wind.h"

const char cmd_wind_summary[] = "generate a turbulent wind field (.bts)";

static void wind_usage(FILE *f)
{
    fprintf(f,
            "usage: owt-hil wind --speed V --seed N --duration S --out FILE.bts [options]\n"
            "  --speed V        mean hub wind speed, m/s (required)\n"
            "  --seed N         random seed (required; same seed, same field bit for bit)\n"
            "  --duration S     record length, s (required; the field is periodic in it)\n"
            "  --out FILE       output TurbSim .bts file (required; an existing one is replaced\n"
            "                   only with --force, never through a symbolic link)\n"
            "  --force          replace an existing --out FILE\n"
            "  --class A|B|C    IEC turbulence category, I_ref 0.16/0.14/0.12 (default A)\n"
            "  --dt S           time step, s (default 0.1)\n"
            "  --grid N         N x N points (default 15)\n"
            "  --size M         grid width = height, m (default 300)\n"
            "  --hub-height M   hub height, m (default 170)\n"
            "  --shear A        power-law exponent (default 0.14)\n"
            "SIGINT/SIGTERM remove the partial output (FILE.part) and exit 128 + the signal.\n");
}

static int num_arg(const char *opt, const char *s, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end || errno || !isfinite(v) || v < lo || v > hi) {
        fprintf(stderr, "owt-hil wind: %s: '%s' is not a number in [%g, %g]\n", opt, s, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int cmd_wind(int argc, char **argv);

/* SIGINT/SIGTERM while the field is generated or written: a partial field is of no use, so
 * the temporary is removed (unlink and _exit are async-signal-safe) and the status is
 * 128 + signo; --out is never created or touched. */
static const char *wind_part;

static void wind_on_signal(int signo)
{
    if (wind_part)
        unlink(wind_part);
    _exit(128 + signo);
}
/* the command line: the field's options (SI units; grid a count) */
struct wind_opts {
    double speed_mps, dur_s, dt_s, grid, size_m, zh_m, shear;
    const char *out;
    unsigned long long seed;
    int have_seed, cls, force;
};

/* --seed N: a non-negative integer */
static int seed_arg(const char *s, unsigned long long *seed)
{
    char *end;
    errno = 0;
    *seed = strtoull(s, &end, 0);
    if (end == s || *end || errno || s[0] == '-') {
        fprintf(stderr, "owt-hil wind: --seed: '%s' is not a non-negative integer\n", s);
        return 1;
    }
    return 0;
}

/* the options into o: -1 to go on, else the exit status (0 after --help) */
static int wind_parse(int argc, char **argv, struct wind_opts *o)
{
    static const struct option opts[] = {
        {"speed", required_argument, NULL, 'V'},
        {"seed", required_argument, NULL, 's'},
        {"duration", required_argument, NULL, 'T'},
        {"out", required_argument, NULL, 'o'},
        {"class", required_argument, NULL, 'c'},
        {"dt", required_argument, NULL, 'd'},
        {"grid", required_argument, NULL, 'g'},
        {"size", required_argument, NULL, 'w'},
        {"hub-height", required_argument, NULL, 'z'},
        {"shear", required_argument, NULL, 'a'},
        {"help", no_argument, NULL, 'h'},
        {"force", no_argument, NULL, 'f'},
        {NULL, 0, NULL, 0},
    };
    int c;
    optind = 1;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int bad = 0;
        switch (c) {
        case 'V':
            bad = num_arg("--speed", optarg, 0.5, 100, &o->speed_mps);
            break;
        case 'T':
            bad = num_arg("--duration", optarg, 1, 1e5, &o->dur_s);
            break;
        case 'd':
            bad = num_arg("--dt", optarg, 1e-3, 10, &o->dt_s);
            break;
        case 'g':
            bad = num_arg("--grid", optarg, 2, 64, &o->grid);
            break;
        case 'w':
            bad = num_arg("--size", optarg, 1, 2000, &o->size_m);
            break;
        case 'z':
            bad = num_arg("--hub-height", optarg, 1, 1000, &o->zh_m);
            break;
        case 'a':
            bad = num_arg("--shear", optarg, 0, 1, &o->shear);
            break;
        case 'o':
            o->out = optarg;
            break;
        case 'f':
            o->force = 1;
            break;
        case 's':
            bad = seed_arg(optarg, &o->seed);
            o->have_seed = 1;
            break;
        case 'c':
            if (strlen(optarg) == 1 && optarg[0] >= 'A' && optarg[0] <= 'C') {
                o->cls = optarg[0] - 'A';
            } else {
                fprintf(stderr, "owt-hil wind: --class: '%s' is not A, B or C\n", optarg);
                bad = 1;
            }
            break;
        case 'h':
            wind_usage(stdout);
            return 0;
        default:
            wind_usage(stderr);
            return 2;
        }
        if (bad)
            return 2;
    }
    if (optind < argc || isnan(o->speed_mps) || isnan(o->dur_s) || !o->out || !o->have_seed ||
        o->grid != floor(o->grid)) {
        wind_usage(stderr);
        return 2;
    }
    return -1;
}

/* the field of p generated and written to --out through its temporary: the exit status */
static int wind_produce(const struct owt_wind_turb_params *p, const struct wind_opts *o)
{
    /* the output's temporary is created (O_EXCL|O_NOFOLLOW) before the work; the field is
     * written to it and moved onto --out at the end */
    struct owt_out of;
    struct owt_diag d;
    char msg[1200];
    if (owt_out_open(&of, o->out, o->force ? OWT_OUT_FORCE : 0, &d)) {
        fprintf(stderr, "owt-hil wind: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 2;
    }
    wind_part = of.tmp[0] ? of.tmp : NULL;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = wind_on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    struct owt_wind *w = NULL;
    int rc = owt_wind_generate(p, &w);
    if (rc) {
        fprintf(stderr, "owt-hil wind: generation failed: %s\n", owt_strerror(rc));
        owt_out_abort(&of);
        return 1;
    }
    char desc[256];
    snprintf(
        desc, sizeof desc,
        "owt-hil wind: IEC 61400-1 NTM class %c, Kaimal, exp. coherence, Veers; V_hub %.3f m/s, "
        "seed %llu, alpha %.3f",
        'A' + o->cls, o->speed_mps, o->seed, o->shear);
    rc = owt_wind_write_bts(w, of.tmp[0] ? of.tmp : o->out, desc);
    owt_wind_free(&w);
    if (rc) {
        fprintf(stderr, "owt-hil wind: %s: %s\n", o->out, owt_strerror(rc));
        owt_out_abort(&of);
        return 1;
    }
    sigset_t ss, old_ss; /* the move onto --out is not interrupted half-way */
    sigemptyset(&ss);
    sigaddset(&ss, SIGINT);
    sigaddset(&ss, SIGTERM);
    sigprocmask(SIG_BLOCK, &ss, &old_ss);
    int crc = owt_out_commit(&of, &d);
    wind_part = NULL;
    sigprocmask(SIG_SETMASK, &old_ss, NULL);
    if (crc) {
        fprintf(stderr, "owt-hil wind: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 1;
    }
    return 0;
}

int cmd_wind(int argc, char **argv)
{
    struct wind_opts o = {.speed_mps = NAN,
                          .dur_s = NAN,
                          .dt_s = 0.1,
                          .grid = 15,
                          .size_m = 300,
                          .zh_m = 170,
                          .shear = 0.14};
    int st = wind_parse(argc, argv, &o);
    if (st >= 0)
        return st;
    struct owt_wind_turb_params p;
    owt_wind_turb_defaults(&p, o.speed_mps, o.dur_s, (uint64_t)o.seed);
    p.turb_class = (enum owt_wind_class)o.cls;
    p.dt_s = o.dt_s;
    size_t nt = (size_t)ceil(o.dur_s / o.dt_s);
    p.nt = nt + (nt & 1u);
    p.ny = p.nz = (size_t)o.grid;
    p.width_m = p.height_m = o.size_m;
    p.hub_height_m = o.zh_m;
    p.shear_exp = o.shear;
    if (o.zh_m - 0.5 * o.size_m <= 0.0) {
        fprintf(
            stderr,
            "owt-hil wind: the grid (%.1f m) reaches below the sea surface at hub height %.1f m\n",
            o.size_m, o.zh_m);
        return 2;
    }
    st = wind_produce(&p, &o);
    if (st)
        return st;
    printf("wrote %s: %zu x %zu points over %.0f m, %zu steps of %.3f s, V_hub %.2f m/s, class %c, "
           "sigma1 %.3f m/s\n",
           o.out, p.ny, p.nz, o.size_m, p.nt, o.dt_s, o.speed_mps, 'A' + o.cls,
           owt_wind_sigma1_mps(p.turb_class, o.speed_mps));
    return 0;
}
