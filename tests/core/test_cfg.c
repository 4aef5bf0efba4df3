/* test_cfg.c: YAML configuration and CSV tables: typed getters, file:line errors, unit
 * suffix rule, unknown keys, includes, --set overrides. */
#include <errno.h>
#include <stdio.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "owt/cfg.h"

static struct owt_cfg *parse(const char *text, struct owt_diag *d)
{
    struct owt_cfg *c = NULL;
    memset(d, 0, sizeof *d);
    owt_cfg_parse(text, strlen(text), "t.yaml", &c, d);
    return c;
}

static void test_getters(void)
{
    struct owt_diag d;
    struct owt_cfg *c = parse("tower:\n  height_m: 150.5\n  n_count: 12\n  fixed: true\n"
                              "  name: iea22\n  ks_m: [1, 2.5, 3e2]\n  kind: sand\n",
                              &d);
    CHECK(c != NULL);
    const struct owt_cfg_node *r = owt_cfg_root(c);
    double h = 0;
    CHECK_OK(owt_cfg_get_double(r, "tower.height_m", OWT_CFG_REQUIRED, 0, 0, 1e3, &h, &d));
    CHECK_NEAR(h, 150.5, 0);
    int64_t n = 0;
    CHECK_OK(owt_cfg_get_int(r, "tower.n_count", 1, 0, 0, 100, &n, &d));
    CHECK_EQ_I64(n, 12);
    int b = 0;
    CHECK_OK(owt_cfg_get_bool(r, "tower.fixed", 1, 0, &b, &d));
    CHECK_EQ_I64(b, 1);
    const char *s = NULL;
    CHECK_OK(owt_cfg_get_string(r, "tower.name", 1, NULL, &s, &d));
    CHECK_STR(s, "iea22");
    double v[4];
    size_t nv = 0;
    CHECK_OK(owt_cfg_get_doubles(r, "tower.ks_m", 1, v, 4, &nv, &d));
    CHECK_EQ_I64(nv, 3);
    CHECK_NEAR(v[2], 300.0, 0);
    static const char *const kinds[] = {"soft_clay", "sand", "stiff_clay", NULL};
    int k = -1;
    CHECK_OK(owt_cfg_get_enum(r, "tower.kind", 1, 0, kinds, &k, &d));
    CHECK_EQ_I64(k, 1);
    double def = 0;
    CHECK_OK(owt_cfg_get_double(r, "tower.missing_m", OWT_CFG_OPTIONAL, 7.0, 0, 10, &def, &d));
    CHECK_NEAR(def, 7.0, 0);
    CHECK_OK(owt_cfg_check_unused(c, &d));
    owt_cfg_free(&c);
    CHECK(c == NULL);
}

static void test_errors(void)
{
    struct owt_diag d;
    struct owt_cfg *c = parse("a:\n  x_m: 1\n  y_m: abc\n  height: 3\n  z_m: 99\n", &d);
    const struct owt_cfg_node *r = owt_cfg_root(c);
    double v;
    CHECK_EQ_I64(owt_cfg_get_double(r, "a.y_m", 1, 0, 0, 10, &v, &d), OWT_E_CONFIG);
    CHECK_EQ_I64(d.line, 3);
    CHECK_STR(d.file, "t.yaml");
    CHECK(strstr(d.msg, "not a finite number") != NULL);
    CHECK_EQ_I64(owt_cfg_get_double(r, "a.height", 1, 0, 0, 10, &v, &d), OWT_E_UNIT);
    CHECK_EQ_I64(owt_cfg_get_double(r, "a.z_m", 1, 0, 0, 10, &v, &d), OWT_E_CONFIG);
    CHECK_EQ_I64(d.line, 5);
    CHECK(strstr(d.msg, "outside") != NULL);
    CHECK_EQ_I64(owt_cfg_get_double(r, "a.q_m", 1, 0, 0, 10, &v, &d), OWT_E_CONFIG);
    CHECK(strstr(d.msg, "missing key 'a.q_m'") != NULL);
    /* x_m never read: the unused check names it and its line */
    CHECK_EQ_I64(owt_cfg_check_unused(c, &d), OWT_E_CONFIG);
    CHECK_EQ_I64(d.line, 2);
    CHECK(strstr(d.msg, "x_m") != NULL);
    owt_cfg_free(&c);

    c = parse("a: [1, 2\nb: 3\n", &d);
    CHECK(c == NULL);
    CHECK(d.line >= 2);
    CHECK(strstr(d.msg, "YAML syntax") != NULL);
    c = parse("a: 1\na: 2\n", &d);
    CHECK(c == NULL);
    CHECK_EQ_I64(d.line, 2);
    CHECK(strstr(d.msg, "duplicate key") != NULL);
    c = parse("a: &x 1\nb: *x\n", &d);
    CHECK(c == NULL);
    CHECK(strstr(d.msg, "aliases") != NULL);
    c = parse("", &d);
    CHECK(c != NULL);
    CHECK_EQ_I64(owt_cfg_kind(owt_cfg_root(c)), OWT_CFG_MAP);
    owt_cfg_free(&c);
}

static void test_include_set_csv(void)
{
    char dir[] = "/tmp/owt_cfg_XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char p1[256], p2[256], p3[256];
    snprintf(p1, sizeof p1, "%s/main.yaml", dir);
    snprintf(p2, sizeof p2, "%s/soil.yaml", dir);
    snprintf(p3, sizeof p3, "%s/t.csv", dir);
    FILE *f = fopen(p1, "w");
    fputs("# top\nsoil: !include soil.yaml\ntable_path: t.csv\n", f);
    fclose(f);
    f = fopen(p2, "w");
    fputs("cu_Pa: 70000\ndamping_ratio: 0.008\nbad_m: [\n", f);
    fclose(f);
    struct owt_diag d;
    struct owt_cfg *c = NULL;
    /* error inside the included file names that file and its line */
    CHECK(owt_cfg_load(p1, &c, &d) == OWT_E_CONFIG);
    CHECK(strstr(d.file, "soil.yaml") != NULL);
    CHECK(d.line >= 3);
    f = fopen(p2, "w");
    fputs("cu_Pa: 70000\ndamping_ratio: 0.008\n", f);
    fclose(f);
    CHECK_OK(owt_cfg_load(p1, &c, &d));
    const struct owt_cfg_node *r = owt_cfg_root(c);
    CHECK_OK(owt_cfg_set(c, "soil.damping_ratio=0.08", &d));
    CHECK_EQ_I64(owt_cfg_set(c, "soil.nope_ratio=1", &d), OWT_E_NOTFOUND);
    double xi = 0, cu = 0;
    CHECK_OK(owt_cfg_get_double(r, "soil.damping_ratio", 1, 0, 0, 1, &xi, &d));
    CHECK_NEAR(xi, 0.08, 0);
    CHECK_OK(owt_cfg_get_double(r, "soil.cu_Pa", 1, 0, 0, 1e7, &cu, &d));
    CHECK_EQ_I64(owt_cfg_line(owt_cfg_child(r, "soil.cu_Pa")), 1);
    CHECK(strstr(owt_cfg_file(owt_cfg_child(r, "soil.cu_Pa")), "soil.yaml") != NULL);
    char path[512];
    CHECK_OK(owt_cfg_get_path(r, "table_path", 1, path, sizeof path, &d));
    CHECK_STR(path, p3);
    CHECK_OK(owt_cfg_check_unused(c, &d));
    owt_cfg_free(&c);

    f = fopen(p3, "w");
    fputs("z_m,ei_Nm2,note\n0,1.5e9,base\n10,2.5e9,\"a, b\"\n", f);
    fclose(f);
    struct owt_csv *t = NULL;
    CHECK_OK(owt_csv_load(p3, &t, &d));
    CHECK_EQ_I64(owt_csv_rows(t), 2);
    CHECK_EQ_I64(owt_csv_cols(t), 3);
    CHECK_EQ_I64(owt_csv_col(t, "ei_Nm2"), 1);
    CHECK_NEAR(owt_csv_num(t, 1, 1), 2.5e9, 0);
    CHECK_STR(owt_csv_text(t, 1, 2), "a, b");
    double col[4];
    CHECK_OK(owt_csv_column(t, "z_m", col, 4, &d));
    CHECK_NEAR(col[1], 10, 0);
    CHECK_EQ_I64(owt_csv_column(t, "note", col, 4, &d), OWT_E_CONFIG);
    CHECK_EQ_I64(d.line, 2);
    owt_csv_free(&t);
    f = fopen(p3, "w");
    fputs("a,b\n1,2\n3\n", f);
    fclose(f);
    CHECK_EQ_I64(owt_csv_load(p3, &t, &d), OWT_E_PARSE);
    CHECK_EQ_I64(d.line, 3);
    unlink(p1);
    unlink(p2);
    unlink(p3);
    rmdir(dir);
}

static void put_file(const char *dir, const char *name, const char *text)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    CHECK(f != NULL);
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

/* load dir/top.yaml; returns the code, d filled */
static int load_top(const char *dir, struct owt_diag *d)
{
    char p[512];
    snprintf(p, sizeof p, "%s/top.yaml", dir);
    struct owt_cfg *c = NULL;
    memset(d, 0, sizeof *d);
    int rc = owt_cfg_load(p, &c, d);
    owt_cfg_free(&c);
    return rc;
}

/* issue 13 item 6: includes stay below the top file's directory, loops are errors, no
 * contents in messages; --set values are blamed on the --set argument */
static void test_include_rules(void)
{
    char top[] = "/tmp/owt_cfg_inc_XXXXXX";
    CHECK(mkdtemp(top) != NULL);
    char dir[300], sub[320], cmd[400];
    snprintf(dir, sizeof dir, "%s/cfg", top);
    snprintf(sub, sizeof sub, "%s/cfg/sub", top);
    CHECK(mkdir(dir, 0777) == 0 && mkdir(sub, 0777) == 0);
    put_file(top, "secret.yaml", "TOPSECRET_line: 1\n");
    struct owt_diag d;
    /* below: fine, also ../ back into the directory from a nested file */
    put_file(dir, "top.yaml", "a: !include sub/a.yaml\n");
    put_file(sub, "a.yaml", "b: !include ../b.yaml\n");
    put_file(dir, "b.yaml", "x_m: 1\n");
    CHECK_OK(load_top(dir, &d));
    /* escapes: .., absolute, a symbolic link out */
    put_file(dir, "top.yaml", "a: !include ../secret.yaml\n");
    CHECK_EQ_I64(load_top(dir, &d), OWT_E_CONFIG);
    CHECK(strstr(d.msg, "outside") != NULL && d.line == 1);
    CHECK(strstr(d.msg, "TOPSECRET") == NULL);
    put_file(dir, "top.yaml", "a: !include /etc/passwd\n");
    CHECK_EQ_I64(load_top(dir, &d), OWT_E_CONFIG);
    CHECK(strstr(d.msg, "outside") != NULL);
    char lnk[400], tgt[400];
    snprintf(lnk, sizeof lnk, "%s/leak.yaml", dir);
    snprintf(tgt, sizeof tgt, "%s/secret.yaml", top);
    CHECK(symlink(tgt, lnk) == 0);
    put_file(dir, "top.yaml", "a: !include leak.yaml\n");
    CHECK_EQ_I64(load_top(dir, &d), OWT_E_CONFIG);
    CHECK(strstr(d.msg, "outside") != NULL);
    CHECK(strstr(d.msg, "TOPSECRET") == NULL);
    /* loops: direct and through another file; a diamond (twice the same file) is fine */
    put_file(dir, "top.yaml", "a: !include top.yaml\n");
    CHECK_EQ_I64(load_top(dir, &d), OWT_E_CONFIG);
    CHECK(strstr(d.msg, "include loop") != NULL);
    put_file(dir, "top.yaml", "a: !include sub/l1.yaml\n");
    put_file(sub, "l1.yaml", "k: !include l2.yaml\n");
    put_file(sub, "l2.yaml", "k: !include l1.yaml\n");
    CHECK_EQ_I64(load_top(dir, &d), OWT_E_CONFIG);
    CHECK(strstr(d.msg, "include loop") != NULL);
    CHECK(strstr(d.file, "l2.yaml") != NULL && d.line == 1);
    put_file(dir, "top.yaml", "a: !include b.yaml\nc: !include b.yaml\n");
    CHECK_OK(load_top(dir, &d));
    /* a directory */
    put_file(dir, "top.yaml", "a: !include sub\n");
    CHECK_EQ_I64(load_top(dir, &d), OWT_E_CONFIG);
    CHECK(strstr(d.msg, "directory") != NULL);
    char tp[400];
    snprintf(tp, sizeof tp, "%s", dir);
    struct owt_cfg *c = NULL;
    CHECK(owt_cfg_load(tp, &c, &d) == -EISDIR);
    CHECK(strstr(d.msg, "directory") != NULL);
    /* a long value is quoted short, printable */
    char big[3000];
    memset(big, 'A', sizeof big);
    /* a YAML escape: the value starts with byte 1 (a prefix: the buffer ends below) */
    memcpy(big, "v_m: \"\\x01", 10); /* NOLINT(bugprone-not-null-terminated-result) */
    memcpy(big + sizeof big - 3, "\"\n", 3);
    struct owt_cfg *pc = NULL;
    CHECK_OK(owt_cfg_parse(big, sizeof big - 1, "big.yaml", &pc, &d));
    if (!pc)
        return;
    double v;
    CHECK_EQ_I64(owt_cfg_get_double(owt_cfg_root(pc), "v_m", 1, 0, 0, 1, &v, &d), OWT_E_CONFIG);
    CHECK(strlen(d.msg) < 120);
    CHECK(strstr(d.msg, "...") != NULL && strchr(d.msg, '\x01') == NULL);
    /* --set: an error about the new value names the argument, not the file */
    CHECK_OK(owt_cfg_set(pc, "v_m=nan", &d));
    CHECK_EQ_I64(owt_cfg_get_double(owt_cfg_root(pc), "v_m", 1, 0, 0, 1, &v, &d), OWT_E_CONFIG);
    CHECK_STR(d.file, "--set v_m=nan");
    CHECK_EQ_I64(d.line, 0);
    owt_cfg_free(&pc);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", top);
    CHECK(system(cmd) == 0);
}

/* field tables: each kind, defaults given or kept, bounds and the first error's line */
struct fields_t {
    double a_m, b_s;
    int64_t n_count;
    int on, mode;
    const char *name;
};

static void test_fields(void)
{
    static const char *const modes[] = {"off", "on", NULL};
    static const struct owt_cfg_field f[] = {
        /* cppcheck takes the unevaluated ((T *)0)->m of the row macros' _Generic and
         * sizeof for a dereference (not in the file-scope tables of src/) */
        // cppcheck-suppress nullPointer
        OWT_CFG_NUM(struct fields_t, "a_m", a_m, 0, 10, 2.5),
        // cppcheck-suppress nullPointer
        OWT_CFG_NUM_KEEP(struct fields_t, "b_s", b_s, 0, 10),
        // cppcheck-suppress nullPointer
        OWT_CFG_NUM(struct fields_t, "n_count", n_count, 1, 9, 3),
        OWT_CFG_BOOL(struct fields_t, "on", on, 1),
        OWT_CFG_ENUM(struct fields_t, "mode", mode, modes, 0),
        OWT_CFG_STR_REQ(struct fields_t, "name", name),
    };
    struct owt_diag d;
    struct owt_cfg *c = parse("n_count: 7\nmode: on\nname: pile\n", &d);
    struct fields_t v = {.b_s = 4.0};
    CHECK_OK(owt_cfg_read_fields(owt_cfg_root(c), f, 6, &v, &d));
    CHECK_NEAR(v.a_m, 2.5, 0); /* the table's default */
    CHECK_NEAR(v.b_s, 4.0, 0); /* kept */
    CHECK_EQ_I64(v.n_count, 7);
    CHECK_EQ_I64(v.on, 1);
    CHECK_EQ_I64(v.mode, 1);
    CHECK_STR(v.name, "pile");
    CHECK_OK(owt_cfg_check_unused(c, &d));
    owt_cfg_free(&c);
    c = parse("a_m: 1\nn_count: 12\nname: p\n", &d);
    CHECK_EQ_I64(owt_cfg_read_fields(owt_cfg_root(c), f, 6, &v, &d), OWT_E_CONFIG);
    CHECK_EQ_I64(d.line, 2); /* n_count out of [1, 9] */
    CHECK_NEAR(v.a_m, 1, 0);
    owt_cfg_free(&c);
    c = parse("a_m: 1\n", &d);
    CHECK_EQ_I64(owt_cfg_read_fields(owt_cfg_root(c), f, 6, &v, &d), OWT_E_CONFIG);
    CHECK(strstr(d.msg, "name") != NULL); /* the required key */
    owt_cfg_free(&c);
}

/* the row kinds beyond the first five: a scaled double, int, uint32_t, uint64_t up to INT64_MAX,
 * a path kept when absent, a copied text that must fit, and the unknown-key check */
struct kinds_t {
    double tilt_rad;
    int n_count;
    uint32_t ring_count;
    uint64_t seed;
    char path[64], name[8];
};

static void test_field_kinds(void)
{
    static const struct owt_cfg_field f[] = {
        OWT_CFG_SCALED(struct kinds_t, "tilt_deg", tilt_rad, -20, 20, 0, 0.5),
        // cppcheck-suppress nullPointer
        OWT_CFG_NUM(struct kinds_t, "n_count", n_count, 1, 9, 3),
        // cppcheck-suppress nullPointer
        OWT_CFG_NUM_KEEP(struct kinds_t, "ring_count", ring_count, 0, 1 << 24),
        // cppcheck-suppress nullPointer
        OWT_CFG_NUM(struct kinds_t, "seed_n", seed, 0, INT64_MAX, 1),
        OWT_CFG_PATH_KEEP(struct kinds_t, "file_path", path),
        OWT_CFG_TEXT(struct kinds_t, "name", name, "x"),
    };
    const struct owt_cfg_field *const tables[] = {f};
    const size_t lens[] = {sizeof f / sizeof f[0]};
    struct owt_diag d;
    struct owt_cfg *c = parse("tilt_deg: 6\nseed_n: 9223372036854775807\nname: pile\n", &d);
    struct kinds_t v = {.ring_count = 8, .path = "kept"};
    CHECK_OK(owt_cfg_read_fields(owt_cfg_root(c), OWT_CFG_TABLE(f), &v, &d));
    CHECK_NEAR(v.tilt_rad, 3.0, 0);
    CHECK_EQ_I64(v.n_count, 3);
    CHECK_EQ_I64(v.ring_count, 8);
    CHECK(v.seed == (uint64_t)INT64_MAX);
    CHECK_STR(v.path, "kept");
    CHECK_STR(v.name, "pile");
    CHECK_OK(owt_cfg_check_keys(owt_cfg_root(c), tables, lens, 1, "t", &d));
    owt_cfg_free(&c);
    c = parse("n_count: 2\nname: too_long_name\n", &d);
    CHECK_EQ_I64(owt_cfg_read_fields(owt_cfg_root(c), OWT_CFG_TABLE(f), &v, &d), OWT_E_CONFIG);
    CHECK_EQ_I64(d.line, 2);
    CHECK(strstr(d.msg, "too long") != NULL);
    owt_cfg_free(&c);
    c = parse("n_count: 2\nnmae: p\n", &d);
    CHECK_EQ_I64(owt_cfg_check_keys(owt_cfg_root(c), tables, lens, 1, "t", &d), OWT_E_CONFIG);
    CHECK_EQ_I64(d.line, 2);
    CHECK(strstr(d.msg, "nmae") != NULL);
    owt_cfg_free(&c);
}

int main(void)
{
    test_getters();
    test_field_kinds();
    test_errors();
    test_include_set_csv();
    test_include_rules();
    test_fields();
    return CHECK_DONE();
}
