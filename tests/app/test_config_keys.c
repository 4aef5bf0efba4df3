/* test_config_keys.c: every configuration the repository ships (the .yaml files below
 * config/ and in src/bench/) is read to its end by its command's reader, no unknown key
 * left; an unknown key planted in a copy of each kind (plant, experiment, sweep, procedure
 * and a procedure step; bus settings, mapping and controller in process) is an error
 * naming the copy, the line and the key, and owt-hil ($OWT_BUILD_DIR/owt-hil, or argv[1])
 * exits with status 2 on it.
 *
 * The readers: plant owt_sim_create (owt-hil sim), experiment exp_load, sweep sw_load,
 * procedure app_test_load, bus settings app_loop_read_bus with owt_emu_check_map of its
 * mapping (owt-hil run, test, sweep), controller owt_ctl_params_from_cfg and
 * owt_ctl_link_create (owt-ctl), soil owt_soil_params_from_cfg, wind owt_wind_create, each
 * followed by owt_cfg_check_unused. A turbulent field is made 20 s long (the same keys
 * read; the 600 s records cost 20 s of CPU). A fragment (turbine, waves, aero) must be
 * included by a plant file, a mapping named by a bus settings file. */
#include <dirent.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>

#include "../../src/app/app_experiment.h"
#include "../../src/app/app_loop.h"
#include "../../src/app/app_sweep.h"
#include "../../src/app/app_test.h"
#include "check.h"
#include "owt/cfg.h"
#include "owt/ctl.h"
#include "owt/dbc.h"
#include "owt/emu.h"
#include "owt/simulator.h"
#include "owt/soil.h"
#include "owt/wind.h"

enum kind { K_PLANT, K_EXP, K_SWEEP, K_PROC, K_BUS, K_MAP, K_CTL, K_SOIL, K_WIND, K_FRAG, K_N };
static const char *const kind_names[K_N] = {"plant", "experiment", "sweep",      "procedure",
                                            "bus",   "mapping",    "controller", "soil",
                                            "wind",  "fragment"};

#define MAX_FILES 256
static char files[MAX_FILES][PATH_MAX];
static size_t n_files;
/* files reached through a plant file's includes or named by a bus settings file */
static char reached[4 * MAX_FILES][PATH_MAX];
static size_t n_reached;
static char src[1024];

static void add_reached(const char *path)
{
    char rp[PATH_MAX];
    if (!realpath(path, rp))
        return;
    for (size_t i = 0; i < n_reached; i++)
        if (!strcmp(reached[i], rp))
            return;
    if (n_reached < sizeof reached / sizeof reached[0])
        snprintf(reached[n_reached++], PATH_MAX, "%s", rp);
}

static int is_reached(const char *path)
{
    char rp[PATH_MAX];
    if (!realpath(path, rp))
        return 0;
    for (size_t i = 0; i < n_reached; i++)
        if (!strcmp(reached[i], rp))
            return 1;
    return 0;
}

static void walk_files(const struct owt_cfg_node *n)
{
    add_reached(owt_cfg_file(n));
    for (size_t i = 0; i < owt_cfg_len(n); i++)
        walk_files(owt_cfg_item(n, i));
}

static int ends_with(const char *s, const char *tail)
{
    size_t a = strlen(s), b = strlen(tail);
    return a >= b && !strcmp(s + a - b, tail);
}

static void collect(const char *dir, int recurse)
{
    DIR *d = opendir(dir);
    CHECK_(d != NULL, "cannot open %s", dir);
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (e->d_name[0] == '.')
            continue;
        char p[PATH_MAX];
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        struct stat st;
        if (stat(p, &st))
            continue;
        if (S_ISDIR(st.st_mode) && recurse)
            collect(p, 1);
        else if (S_ISREG(st.st_mode) && ends_with(p, ".yaml") && n_files < MAX_FILES)
            snprintf(files[n_files++], PATH_MAX, "%s", p);
    }
    closedir(d);
}

static int cmp_path(const void *a, const void *b)
{
    return strcmp(a, b);
}

static enum kind classify(const char *path)
{
    struct owt_cfg *c = NULL;
    struct owt_diag d = {0};
    char msg[1200];
    int rc = owt_cfg_load(path, &c, &d);
    CHECK_(rc == 0, "%s: %s", path, owt_diag_format(&d, msg, sizeof msg));
    if (rc)
        return K_FRAG;
    const struct owt_cfg_node *r = owt_cfg_root(c);
    static const struct {
        const char *key;
        enum kind k;
    } keys[] = {
        {"experiment", K_EXP},
        {"sweep", K_SWEEP},
        {"procedure", K_PROC},
        {"procedures", K_PROC},
        {"suite", K_PROC},
        {"ctl", K_CTL},
        {"tx", K_MAP},
        {"dbc", K_BUS},
        {"simulation", K_PLANT},
        {"layers", K_SOIL},
        {"hub_speed_mps", K_WIND},
    };
    enum kind k = K_FRAG;
    for (size_t i = 0; k == K_FRAG && i < sizeof keys / sizeof keys[0]; i++)
        if (owt_cfg_child(r, keys[i].key))
            k = keys[i].k;
    owt_cfg_free(&c);
    return k;
}

static int read_plant(const char *path, struct owt_diag *d)
{
    struct owt_cfg *c = NULL;
    struct owt_sim *sim = NULL;
    struct owt_sim_opts o;
    owt_sim_opts_default(&o);
    int rc = owt_cfg_load(path, &c, d);
    /* a turbulent field of 20 s, not the record's 600 s: the same keys read, seconds less */
    if (!rc && owt_cfg_set(c, "wind.duration_s=20", d) == OWT_E_NOTFOUND)
        memset(d, 0, sizeof *d);
    if (!rc)
        rc = owt_sim_create(owt_cfg_root(c), &o, &sim, d);
    if (!rc)
        rc = owt_cfg_check_unused(c, d);
    if (!rc)
        walk_files(owt_cfg_root(c));
    owt_sim_free(&sim);
    owt_cfg_free(&c);
    return rc;
}

static int read_bus(const char *path, struct owt_diag *d)
{
    struct app_loop l;
    int rc = app_loop_read_bus(&l, path, d);
    if (!rc)
        rc = owt_emu_check_map(l.dbc, owt_cfg_root(l.map), &l.ls.params, d);
    if (!rc)
        rc = owt_cfg_check_unused(l.map, d);
    if (!rc)
        add_reached(l.files.busmap);
    app_loop_free(&l);
    return rc;
}

static int read_ctl(const char *path, struct owt_diag *d)
{
    struct owt_cfg *c = NULL, *map = NULL;
    struct owt_dbc *dbc = NULL;
    struct owt_ctl_link *link = NULL;
    struct owt_ctl_params p;
    char dbc_path[PATH_MAX], map_path[PATH_MAX];
    snprintf(dbc_path, sizeof dbc_path, "%s/can/owt.dbc", src);
    snprintf(map_path, sizeof map_path, "%s/config/busmap.yaml", src);
    int rc = owt_cfg_load(path, &c, d);
    const struct owt_cfg_node *ctl = rc ? NULL : owt_cfg_child(owt_cfg_root(c), "ctl");
    if (!rc)
        rc = owt_ctl_params_from_cfg(ctl, &p, d);
    if (!rc)
        rc = owt_dbc_load(dbc_path, &dbc, d);
    if (!rc)
        rc = owt_cfg_load(map_path, &map, d);
    if (!rc)
        rc = owt_ctl_link_create(dbc, owt_cfg_root(map), owt_cfg_child(ctl, "constants"), p.dt_s,
                                 &link, d);
    if (!rc)
        rc = owt_cfg_check_unused(c, d);
    owt_ctl_link_free(&link);
    owt_cfg_free(&map);
    owt_dbc_free(&dbc);
    owt_cfg_free(&c);
    return rc;
}

static int read_soil(const char *path, struct owt_diag *d)
{
    struct owt_cfg *c = NULL;
    struct owt_soil_params *p = calloc(1, sizeof *p);
    int rc = p ? owt_cfg_load(path, &c, d) : OWT_E_NOMEM;
    if (!rc) /* the geometry of the IEA-22 monopile (config/turbine.yaml) */
        rc = owt_soil_params_from_cfg(owt_cfg_root(c), 10.0, 45.0, p, d);
    if (!rc)
        rc = owt_cfg_check_unused(c, d);
    owt_cfg_free(&c);
    free(p);
    return rc;
}

/* a wind file alone (owt-hil wind, src/bench): owt_wind_create */
static int read_wind(const char *path, struct owt_diag *d)
{
    struct owt_cfg *c = NULL;
    struct owt_wind *w = NULL;
    int rc = owt_cfg_load(path, &c, d);
    if (!rc && owt_cfg_set(c, "duration_s=20", d) == OWT_E_NOTFOUND)
        memset(d, 0, sizeof *d);
    if (!rc)
        rc = owt_wind_create(owt_cfg_root(c), &w, d);
    if (!rc)
        rc = owt_cfg_check_unused(c, d);
    owt_wind_free(&w);
    owt_cfg_free(&c);
    return rc;
}

static int read_file(const char *path, enum kind k, struct owt_diag *d)
{
    switch (k) {
    case K_PLANT:
        return read_plant(path, d);
    case K_EXP: {
        struct exp_spec *s = calloc(1, sizeof *s);
        int rc = s ? exp_load(path, s, d) : OWT_E_NOMEM;
        free(s);
        return rc;
    }
    case K_SWEEP: {
        struct sw_spec s;
        int rc = sw_load(path, &s, d);
        sw_spec_free(&s);
        return rc;
    }
    case K_PROC: {
        struct t_suite *s = calloc(1, sizeof *s);
        int rc = s ? app_test_load(path, s, d) : OWT_E_NOMEM;
        if (s)
            app_test_free(s);
        free(s);
        return rc;
    }
    case K_BUS:
        return read_bus(path, d);
    case K_CTL:
        return read_ctl(path, d);
    case K_SOIL:
        return read_soil(path, d);
    case K_WIND:
        return read_wind(path, d);
    default:
        return 0; /* checked through the files that include or name it */
    }
}

/* ---- planted keys ------------------------------------------------------------------- */

static char tmp[1024];

/* Copy rel (under config/ of the copied tree) with "bogus_planted_key: 1" inserted after the
 * line that opens the mapping `under` (indented as the next line), after the first line
 * holding the list item `under` ("- at_s:"), or appended at the top level when under is
 * NULL. Returns the line the key is on, 0 on failure; the copy's path in out. */
static int plant(const char *rel, const char *under, char *out, size_t size)
{
    char orig[PATH_MAX];
    snprintf(orig, sizeof orig, "%s/config/%s", src, rel);
    snprintf(out, size, "%s/config/%s", tmp, rel);
    FILE *in = fopen(orig, "r"), *o = fopen(out, "w");
    int line = 0, at = 0, want = 0;
    char buf[4096], head[64];
    snprintf(head, sizeof head, "%s:", under ? under : "");
    while (in && o && fgets(buf, sizeof buf, in)) {
        line++;
        if (want && buf[0] != '#' && buf[0] != '\n') {
            int ind = (int)strspn(buf, " ");
            fprintf(o, "%*sbogus_planted_key: 1\n", ind, "");
            at = line;
            want = 0;
            line++;
        }
        fputs(buf, o);
        const char *item = under && under[0] == '-' ? strstr(buf, under) : NULL;
        if (item && !at) { /* "- key:" of a list item: the next key of that item */
            fprintf(o, "%*sbogus_planted_key: 1\n", (int)(item - buf) + 2, "");
            at = ++line;
        } else if (under && !at && !strncmp(buf, head, strlen(head))) {
            want = 1;
        }
    }
    if (!under && o) {
        fprintf(o, "bogus_planted_key: 1\n");
        at = line + 1;
    }
    if (in)
        fclose(in);
    if (o)
        fclose(o);
    return at;
}

/* The diagnostic names the copy, the line and the key. */
static void check_diag(const char *what, const struct owt_diag *d, const char *copy, int line)
{
    CHECK_(!strcmp(d->file, copy) && d->line == line && strstr(d->msg, "'bogus_planted_key'"),
           "%s: planted at %s:%d, reported %s:%d: %s", what, copy, line, d->file, d->line, d->msg);
}

/* owt-hil's exit status 2 and the message "COPY:LINE: ... 'bogus_planted_key'". */
static void check_cmd(const char *what, const char *cmd, const char *copy, int line)
{
    char out[8192] = "", want[PATH_MAX + 32];
    FILE *p = popen(cmd, "r");
    CHECK_(p != NULL, "%s: cannot run %s", what, cmd);
    if (!p)
        return;
    size_t n = fread(out, 1, sizeof out - 1, p);
    out[n] = '\0';
    int st = pclose(p);
    snprintf(want, sizeof want, "%s:%d:", copy, line);
    CHECK_(WIFEXITED(st) && WEXITSTATUS(st) == 2 && strstr(out, want) &&
               strstr(out, "unknown key 'bogus_planted_key'"),
           "%s: %s: status %d, want 2 and '%s ... unknown key': %s", what, cmd,
           WIFEXITED(st) ? WEXITSTATUS(st) : -1, want, out);
}

static void planted(const char *hil)
{
    snprintf(tmp, sizeof tmp, "%s/config_keys.XXXXXX",
             getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    CHECK(mkdtemp(tmp) != NULL);
    char cmd[4 * PATH_MAX];
    snprintf(cmd, sizeof cmd, "cp -r '%s/config' '%s/can' '%s'", src, src, tmp);
    CHECK(system(cmd) == 0);
    snprintf(cmd, sizeof cmd, "%s/config", tmp);
    setenv("OWT_CONFIG_ROOT", cmd, 1); /* the copies include each other */
    static const struct {
        const char *rel, *under, *cmd, *opts; /* cmd NULL: in process only */
        enum kind k;
    } cases[] = {
        {"default.yaml", "simulation", "sim", "--duration 0.01 --config", K_PLANT},
        {"experiments/demo.yaml", "experiment", "experiment", "", K_EXP},
        {"sweeps/dlc12.yaml", "sweep", "sweep", "", K_SWEEP},
        {"tests/pitch_limits.yaml", "procedure", "test", "", K_PROC},
        {"tests/pitch_limits.yaml", "- at_s:", "test", "", K_PROC}, /* in a step */
        {"bus.yaml", NULL, NULL, NULL, K_BUS},
        {"ctl.yaml", "ctl", NULL, NULL, K_CTL},
    };
    char copy[PATH_MAX];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int line = plant(cases[i].rel, cases[i].under, copy, sizeof copy);
        CHECK_(line > 0, "%s: could not plant a key", cases[i].rel);
        struct owt_diag d = {0};
        CHECK_(read_file(copy, cases[i].k, &d) != 0, "%s: planted key not reported", copy);
        check_diag(kind_names[cases[i].k], &d, copy, line);
        if (cases[i].cmd) {
            snprintf(cmd, sizeof cmd, "'%s' %s --out '%s/out.%s' %s '%s' 2>&1", hil, cases[i].cmd,
                     tmp, cases[i].cmd, cases[i].opts, copy);
            check_cmd(kind_names[cases[i].k], cmd, copy, line);
        }
        snprintf(cmd, sizeof cmd, "cp '%s/config/%s' '%s'", src, cases[i].rel, copy);
        CHECK(system(cmd) == 0); /* the copy restored for the next case */
    }
    /* a mapping: planted in the copy the copied bus.yaml names */
    int line = plant("busmap.yaml", NULL, copy, sizeof copy);
    char bus[PATH_MAX];
    snprintf(bus, sizeof bus, "%s/config/bus.yaml", tmp);
    struct owt_diag d = {0};
    CHECK_(line > 0 && read_bus(bus, &d) != 0, "busmap.yaml: planted key not reported");
    check_diag("mapping", &d, copy, line);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    CHECK(system(cmd) == 0);
}

int main(int argc, char **argv)
{
    char hil[PATH_MAX];
    const char *bd = getenv("OWT_BUILD_DIR");
    snprintf(hil, sizeof hil, "%s/owt-hil", bd ? bd : ".");
    if (argc > 1)
        snprintf(hil, sizeof hil, "%s", argv[1]);
    CHECK_(access(hil, X_OK) == 0, "no owt-hil at %s", hil);
    check_source_path(src, sizeof src, "");
    src[strlen(src) - 1] = '\0'; /* the trailing '/' */
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%s/config", src);
    collect(dir, 1);
    snprintf(dir, sizeof dir, "%s/src/bench", src);
    collect(dir, 0);
    qsort(files, n_files, sizeof files[0], cmp_path);
    /* the environment an experiment's "$NAME" paths come from (rosco_td.yaml) */
    setenv("OWT_ROSCO_LIB", "/nonexistent/libdiscon.so", 0);
    setenv("OWT_ROSCO_DISCON_IN", "/nonexistent/DISCON.IN", 0);
    CHECK_(n_files > 40, "only %zu configuration files found", n_files);
    enum kind kinds[MAX_FILES];
    size_t per_kind[K_N] = {0};
    /* the count once: the analyzer cannot tell that the readers called below leave the
     * global alone, and would see the second loop read kinds[] past what the first set */
    const size_t n = n_files;
    for (size_t i = 0; i < n; i++) {
        kinds[i] = classify(files[i]);
        per_kind[kinds[i]]++;
        struct owt_diag d = {0};
        char msg[1200];
        clock_t c0 = clock();
        int rc = read_file(files[i], kinds[i], &d);
        printf("%6.2f s CPU  %-10s %s\n", (double)(clock() - c0) / CLOCKS_PER_SEC,
               kind_names[kinds[i]], files[i] + strlen(src) + 1);
        CHECK_(rc == 0, "%s (%s): %s", files[i], kind_names[kinds[i]],
               owt_diag_format(&d, msg, sizeof msg));
    }
    for (size_t i = 0; i < n; i++)
        if (kinds[i] == K_FRAG || kinds[i] == K_MAP)
            CHECK_(is_reached(files[i]), "%s (%s): no plant or bus settings file reads it",
                   files[i], kind_names[kinds[i]]);
    for (int k = 0; k < K_N; k++)
        printf("%s: %zu files\n", kind_names[k], per_kind[k]);
    planted(hil);
    return CHECK_DONE();
}
