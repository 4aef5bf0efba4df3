/* test_discon_infile.c: discon_set of an experiment case (app_experiment.c,
 * exp_discon_infile_write): the value of each named key is replaced in the copy, the rest of
 * the file is kept byte for byte, a quoted relative table name (PerfFileName) becomes
 * absolute against the original's folder, an unknown key is an error and leaves no file;
 * and an experiment option naming a DISCON library through an unset environment variable is
 * refused with the variable's name. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "../../src/app/app_experiment.h"

static char dir[64];

static void put(const char *name, const char *text)
{
    char p[256];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

static char *slurp(const char *path)
{
    static char buf[8192];
    FILE *f = fopen(path, "r");
    if (!f)
        return NULL;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    return buf;
}

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/owt_dinf_XXXXXX");
    if (!mkdtemp(dir))
        return 1;
    char sub[128], src[256], dst[256], want[1024];
    snprintf(sub, sizeof sub, "%s/deck", dir);
    mkdir(sub, 0755);
    put("deck/DISCON.IN", "! Controller parameter input file\n"
                          "2                   ! LoggingLevel\t\t- 0: none\n"
                          "0                   ! TD_Mode         - Tower damper mode\n"
                          "0.00000             ! FA_KI\t\t\t\t- Integral gain\n"
                          "\"../perf/Cp_Ct_Cq.txt\"    ! PerfFileName      - table\n"
                          "1 2 3               ! PC_GS_angles - list\n");
    snprintf(src, sizeof src, "%s/DISCON.IN", sub);
    snprintf(dst, sizeof dst, "%s/copy.IN", dir);
    const char sets[3][EXP_SET] = {"TD_Mode=1", "FA_KI=0.005", "LoggingLevel=0"};
    struct owt_diag d = {0};
    CHECK_OK(exp_discon_infile_write(src, dst, sets, 3, &d));
    snprintf(want, sizeof want,
             "! Controller parameter input file\n"
             "0                   ! LoggingLevel\t\t- 0: none\n"
             "1                   ! TD_Mode         - Tower damper mode\n"
             "0.005               ! FA_KI\t\t\t\t- Integral gain\n"
             "\"%s/../perf/Cp_Ct_Cq.txt\"    ! PerfFileName      - table\n"
             "1 2 3               ! PC_GS_angles - list\n",
             sub);
    const char *got = slurp(dst);
    CHECK(got != NULL);
    if (got)
        CHECK_STR(got, want);
    /* an unknown key: error naming it, no file */
    const char bad[1][EXP_SET] = {"NoSuchKey=3"};
    char dst2[256];
    snprintf(dst2, sizeof dst2, "%s/copy2.IN", dir);
    memset(&d, 0, sizeof d);
    CHECK(exp_discon_infile_write(src, dst2, bad, 1, &d) == OWT_E_CONFIG);
    CHECK(strstr(d.msg, "NoSuchKey") != NULL);
    CHECK(access(dst2, F_OK) != 0);
    /* an experiment naming the library through an unset variable */
    put("exp.yaml", "experiment:\n  emulator_config: e.yaml\n  controller_config: c.yaml\n"
                    "  bus_config: b.yaml\n  duration_s: 10\n  dt_s: 0.02\n  compare: c\n"
                    "  baseline: r\n  matrix:\n    - dimension: c\n      options:\n"
                    "        - {name: r, discon: $OWT_TEST_NO_SUCH_VAR, discon_infile: x.in}\n");
    put("b.yaml", "dbc: x.dbc\nbusmap: m.yaml\n");
    unsetenv("OWT_TEST_NO_SUCH_VAR");
    char ep[256];
    snprintf(ep, sizeof ep, "%s/exp.yaml", dir);
    struct exp_spec *s = calloc(1, sizeof *s);
    memset(&d, 0, sizeof d);
    CHECK(s && exp_load(ep, s, &d) == OWT_E_CONFIG);
    CHECK(strstr(d.msg, "OWT_TEST_NO_SUCH_VAR is not set") != NULL);
    if (!strstr(d.msg, "OWT_TEST_NO_SUCH_VAR"))
        printf("message: %s\n", d.msg);
    /* set: the option loads with the library and the infile */
    setenv("OWT_TEST_NO_SUCH_VAR", "/lib/libdiscon.so", 1);
    memset(&d, 0, sizeof d);
    int rc = exp_load(ep, s, &d);
    CHECK_OK(rc);
    if (rc)
        printf("message: %s\n", d.msg);
    else {
        CHECK_STR(s->dim[0].opt[0].discon, "/lib/libdiscon.so");
        struct exp_case c[2];
        CHECK_EQ_U64(exp_expand(s, 0, c, 2), 1);
        CHECK(c[0].discon && !strcmp(c[0].discon, "/lib/libdiscon.so"));
        /* labelled by the library's file name and its overrides, not "owt-ctl" */
        s->dim[0].opt[0].n_discon_set = 2;
        snprintf(s->dim[0].opt[0].discon_set[0], EXP_SET, "TD_Mode=1");
        snprintf(s->dim[0].opt[0].discon_set[1], EXP_SET, "FA_KI=0.005");
        char ctl[EXP_SET];
        exp_case_controller(s, &c[0], ctl, sizeof ctl);
        CHECK_STR(ctl, "libdiscon.so (TD_Mode=1, FA_KI=0.005)");
        s->dim[0].opt[0].n_discon_set = 0;
        exp_case_controller(s, &c[0], ctl, sizeof ctl);
        CHECK_STR(ctl, "libdiscon.so");
    }
    free(s);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        printf("note: %s left\n", dir);
    return CHECK_DONE();
}
