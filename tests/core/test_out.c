/* test_out.c: output files (owt/out.h): no symlink followed, nothing replaced without FORCE,
 * no half-written file left, output directories empty or forced. */

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "owt/out.h"

static char dir[256];

static const char *at(const char *name)
{
    static char buf[8][512];
    static int k;
    k = (k + 1) % 8;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
    return buf[k];
}

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    CHECK(f != NULL);
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

static int has(const char *path, const char *text)
{
    char buf[256] = "";
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return !strcmp(buf, text);
}

static int exists(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0;
}

static void test_new_file(void)
{
    struct owt_out o;
    struct owt_diag d;
    CHECK_OK(owt_out_open(&o, at("a.csv"), 0, &d));
    fputs("x\n", o.f);
    CHECK(!exists(at("a.csv"))); /* nothing at the target until committed */
    CHECK(exists(at("a.csv.part")));
    CHECK_OK(owt_out_commit(&o, &d));
    CHECK(has(at("a.csv"), "x\n"));
    CHECK(!exists(at("a.csv.part")));
    /* exists: refused without FORCE, replaced with it */
    CHECK_EQ_I64(owt_out_open(&o, at("a.csv"), 0, &d), -EEXIST);
    CHECK(strstr(d.msg, "--force") != NULL);
    CHECK(!exists(at("a.csv.part")));
    CHECK_OK(owt_out_open(&o, at("a.csv"), OWT_OUT_FORCE, &d));
    fputs("y\n", o.f);
    CHECK_OK(owt_out_commit(&o, &d));
    CHECK(has(at("a.csv"), "y\n"));
    /* abort leaves nothing */
    CHECK_OK(owt_out_open(&o, at("b.csv"), 0, &d));
    fputs("half", o.f);
    owt_out_abort(&o);
    owt_out_abort(&o);
    CHECK(!exists(at("b.csv")) && !exists(at("b.csv.part")));
}

static void test_symlinks(void)
{
    struct owt_out o;
    struct owt_diag d;
    put(at("victim"), "secret\n");
    /* a symlink at the target: refused; with FORCE the link is replaced, not its target */
    CHECK(symlink(at("victim"), at("l.csv")) == 0);
    CHECK_EQ_I64(owt_out_open(&o, at("l.csv"), 0, &d), -EEXIST);
    CHECK(strstr(d.msg, "symbolic link") != NULL);
    CHECK_OK(owt_out_open(&o, at("l.csv"), OWT_OUT_FORCE, &d));
    fputs("new\n", o.f);
    CHECK_OK(owt_out_commit(&o, &d));
    CHECK(has(at("victim"), "secret\n"));
    CHECK(has(at("l.csv"), "new\n"));
    /* a planted temporary symlink: refused, its target untouched */
    CHECK(symlink(at("victim"), at("p.csv.part")) == 0);
    CHECK_EQ_I64(owt_out_open(&o, at("p.csv"), 0, &d), -EEXIST);
    CHECK(strstr(d.msg, ".part") != NULL);
    CHECK(has(at("victim"), "secret\n"));
    CHECK_OK(owt_out_open(&o, at("p.csv"), OWT_OUT_FORCE, &d));
    fputs("p\n", o.f);
    CHECK_OK(owt_out_commit(&o, &d));
    CHECK(has(at("victim"), "secret\n"));
    CHECK(has(at("p.csv"), "p\n"));
    /* DIRECT: a symlink is refused; FORCE removes the link and creates a file */
    CHECK(symlink(at("victim"), at("d.log")) == 0);
    CHECK_EQ_I64(owt_out_open(&o, at("d.log"), OWT_OUT_DIRECT, &d), -EEXIST);
    CHECK_OK(owt_out_open(&o, at("d.log"), OWT_OUT_DIRECT | OWT_OUT_FORCE, &d));
    CHECK(!exists(at("d.log.part")));
    fputs("log\n", o.f);
    CHECK_OK(owt_out_commit(&o, &d));
    CHECK(has(at("victim"), "secret\n"));
    CHECK(has(at("d.log"), "log\n"));
    /* a dangling symlink counts as existing too */
    CHECK(symlink(at("nowhere"), at("g.csv")) == 0);
    CHECK_EQ_I64(owt_out_open(&o, at("g.csv"), OWT_OUT_DIRECT, &d), -EEXIST);
    CHECK(!exists(at("nowhere")));
}

static void test_special(void)
{
    struct owt_out o;
    struct owt_diag d;
    CHECK_OK(owt_out_open(&o, "/dev/null", 0, &d));
    fputs("z", o.f);
    CHECK_OK(owt_out_commit(&o, &d));
    CHECK_EQ_I64(owt_out_open(&o, dir, OWT_OUT_FORCE, &d), -EISDIR);
    CHECK(strstr(d.msg, "directory") != NULL);
    CHECK_EQ_I64(owt_out_check(at("nodir/x.csv"), 0, &d), -ENOENT);
    CHECK(strstr(d.msg, "directory") != NULL);
    CHECK(owt_out_open(&o, at("nodir/x.csv"), 0, &d) == -ENOENT);
    CHECK_EQ_I64(owt_out_check(at("victim/x.csv"), 0, &d), -ENOTDIR);
}

static void test_dirs(void)
{
    struct owt_diag d;
    CHECK_OK(owt_out_dir(at("o1"), 0, &d)); /* created */
    CHECK_OK(owt_out_dir(at("o1"), 0, &d)); /* exists, empty */
    put(at("o1/f"), "1");
    CHECK_EQ_I64(owt_out_dir(at("o1"), 0, &d), -ENOTEMPTY);
    CHECK(strstr(d.msg, "--force") != NULL);
    CHECK_OK(owt_out_dir(at("o1"), OWT_OUT_FORCE, &d));
    CHECK(symlink(at("o1"), at("o2")) == 0);
    CHECK_EQ_I64(owt_out_dir(at("o2"), OWT_OUT_FORCE, &d), -ELOOP);
    CHECK_EQ_I64(owt_out_dir(at("o2/"), OWT_OUT_FORCE, &d), -ELOOP);
    CHECK_EQ_I64(owt_out_dir(at("victim"), 0, &d), -ENOTDIR);
}

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/owt_test_out.XXXXXX");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    test_new_file();
    test_symlinks();
    test_special();
    test_dirs();
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "cannot remove %s\n", dir);
    return CHECK_DONE();
}
