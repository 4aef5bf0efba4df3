/* cmd_test.c: `owt-hil test FILE.yaml`: test procedures for controller firmware
 * (docs/testing-firmware.md) run in lock-step (owt/ctl_loop.h), in process or over a
 * SocketCAN interface, against owt-ctl's law, a DISCON library or an external controller
 * on the bus (--controller): one procedure, several, or a suite of procedure files
 * (app_test_load.c), each run (app_test_run.c) to a verdict per expectation with its
 * deciding time and value and a verdict per procedure; JUnit XML and a markdown report
 * (app_test_report.c). Exit 0 all passed, 1 a procedure failed or stopped (error), 2 bad
 * usage or input. */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_test.h"
#include "owt/out.h"

const char cmd_test_summary[] =
    "run test procedures (stimuli, expectations, verdicts, JUnit) against a controller";

int cmd_test(int argc, char **argv);

static void usage(FILE *f)
{
    fprintf(f, "usage: owt-hil test PROCEDURE.yaml [--in-process | --bus IFACE]\n"
               "                    [--controller owt-ctl | discon:LIB,INFILE | external]\n"
               "                    [--junit FILE] [--out DIR] [--force]\n"
               "  runs the file's procedures (one, a list, or a suite of files) against\n"
               "  owt-ctl's law in process (lock-step, loop backend) and prints one verdict\n"
               "  line per expectation and one per procedure (docs/testing-firmware.md).\n"
               "  --bus IFACE   the same lock-step run with the emulator and the controller on\n"
               "                two SocketCAN endpoints of IFACE (nothing else sending on it):\n"
               "                the same frames, verdicts and deciding values\n"
               "  --controller  owt-ctl: owt-ctl's law (default); discon:LIB,INFILE: the DISCON\n"
               "                library LIB with its parameter file INFILE, hosted here (default\n"
               "                bus configuration config/bus_discon.yaml); external (with --bus):\n"
               "                the lock-step master already on IFACE (owt-ctl --lockstep, a\n"
               "                firmware), one run of it per procedure; ctl_set is not applied\n"
               "  --junit FILE  JUnit XML, one testsuite per procedure, one testcase per "
               "expectation\n"
               "  --out DIR     DIR/report.md and DIR/NAME.log per procedure, the run's log\n"
               "                that owt-hil resim re-simulates (DIR created; empty unless "
               "--force)\n"
               "  exit 0: every procedure passed; 1: a failure or an error; 2: bad input\n");
}

/* The verdict of a run procedure. */
static void settle(struct t_proc *p)
{
    p->status = V_PASS;
    if (p->error[0])
        p->status = V_ERROR;
    for (size_t i = 0; i < p->n_ex && p->status == V_PASS; i++)
        if (p->ex[i].verdict != V_PASS)
            p->status = V_FAIL;
}

static int write_outputs(const struct t_suite *s, const char *junit, const char *out,
                         unsigned flags)
{
    int st = 0, rc;
    if (junit && (rc = app_test_junit(junit, s, flags))) {
        fprintf(stderr, "owt-hil test: %s: cannot write: %s\n", junit, owt_strerror(rc));
        st = 1;
    }
    if (out) {
        char rp[T_PATH + 16];
        snprintf(rp, sizeof rp, "%s/report.md", out);
        if ((rc = app_test_report(rp, s, flags))) {
            fprintf(stderr, "owt-hil test: %s: cannot write: %s\n", rp, owt_strerror(rc));
            st = 1;
        }
    }
    return st;
}

int cmd_test(int argc, char **argv)
{
    const char *file = NULL, *junit = NULL, *out = NULL, *iface = NULL;
    int force = 0, controller = T_CTL_OWT;
    char lib[T_PATH] = "", infile[T_PATH] = "";
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--in-process")) {
            iface = NULL;
        } else if (!strcmp(argv[i], "--bus") && i + 1 < argc) {
            iface = argv[++i];
            if (!iface[0] || strlen(iface) >= 16) { /* IFNAMSIZ */
                fprintf(stderr, "owt-hil test: --bus: not an interface name\n");
                return 2;
            }
        } else if (!strcmp(argv[i], "--controller") && i + 1 < argc) {
            const char *c = argv[++i], *comma = strchr(c, ',');
            if (!strcmp(c, "owt-ctl")) {
                controller = T_CTL_OWT;
            } else if (!strcmp(c, "external")) {
                controller = T_CTL_EXTERNAL;
            } else if (!strncmp(c, "discon:", 7) && comma && comma > c + 7 && comma[1] &&
                       comma - (c + 7) < T_PATH && strlen(comma + 1) < T_PATH) {
                controller = T_CTL_DISCON;
                snprintf(lib, sizeof lib, "%.*s", (int)(comma - (c + 7)), c + 7);
                snprintf(infile, sizeof infile, "%s", comma + 1);
            } else {
                fprintf(stderr, "owt-hil test: --controller: want owt-ctl, discon:LIB,INFILE or "
                                "external\n");
                return 2;
            }
        } else if (!strcmp(argv[i], "--force")) {
            force = 1;
        } else if (!strcmp(argv[i], "--junit") && i + 1 < argc) {
            junit = argv[++i];
        } else if (!strcmp(argv[i], "--out") && i + 1 < argc) {
            out = argv[++i];
        } else if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] == '-' || file) {
            fprintf(stderr, "owt-hil test: unexpected argument\n");
            usage(stderr);
            return 2;
        } else {
            file = argv[i];
        }
    }
    if (!file) {
        usage(stderr);
        return 2;
    }
    if (controller == T_CTL_EXTERNAL && !iface) {
        fprintf(stderr, "owt-hil test: --controller external needs --bus IFACE\n");
        return 2;
    }
    unsigned flags = force ? OWT_OUT_FORCE : 0;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    char msg[1200];
    if ((out && owt_out_dir(out, flags, &d)) || (junit && owt_out_check(junit, flags, &d))) {
        fprintf(stderr, "owt-hil test: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 2;
    }
    struct t_suite *s = calloc(1, sizeof *s);
    if (!s)
        return 1;
    int st = 0;
    if (app_test_load(file, s, &d)) {
        fprintf(stderr, "owt-hil test: %s\n", owt_diag_format(&d, msg, sizeof msg));
        st = 2;
        goto done;
    }
    for (size_t k = 0; k < s->n; k++) {
        struct t_proc *p = s->procs[k];
        if (out) { /* the name as a file name: other than [A-Za-z0-9_.-] becomes '_' */
            int n = snprintf(p->log, sizeof p->log, "%s/", out);
            for (const char *c = p->name; *c && n + 5 < (int)sizeof p->log; c++)
                p->log[n++] =
                    (isalnum((unsigned char)*c) || strchr("_.-", *c)) && c[0] != '.' ? *c : '_';
            snprintf(p->log + n, sizeof p->log - (size_t)n, ".log");
            snprintf(p->out_dir, sizeof p->out_dir, "%s", out);
            p->log_flags = flags;
        }
        if (iface)
            snprintf(p->iface, sizeof p->iface, "%s", iface);
        p->controller = controller;
        snprintf(p->discon_lib, sizeof p->discon_lib, "%s", lib);
        snprintf(p->discon_infile, sizeof p->discon_infile, "%s", infile);
        if (controller != T_CTL_OWT && (p->n_ctl_set || p->ctl[0]))
            fprintf(stderr,
                    "owt-hil test: note: %s: ctl_set and controller_config are owt-ctl's, not "
                    "applied to this controller\n",
                    p->name);
        int rc = app_test_run(p);
        if (rc && p->input_error) {
            fprintf(stderr, "owt-hil test: %s\n", p->error);
            st = 2;
            goto done;
        }
        settle(p);
        app_test_print(p);
        if (p->status != V_PASS)
            st = 1;
    }
    if (s->n > 1) {
        size_t n_pass = 0;
        for (size_t k = 0; k < s->n; k++)
            n_pass += s->procs[k]->status == V_PASS;
        printf("suite %s: %zu of %zu procedures passed\n", s->name, n_pass, s->n);
    }
    if (write_outputs(s, junit, out, flags))
        st = 1;
done:
    app_test_free(s);
    free(s);
    return st;
}
