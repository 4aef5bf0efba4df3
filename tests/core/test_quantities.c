/* test_quantities.c: the one list of outputs and commands (owt/quantities.h).
 *  - names are unique, end with their unit's suffix, and the C form finds the same row;
 *  - offsets lie inside the structs and do not overlap;
 *  - the table of mappable quantities in docs/bus.md is the list (run with --print to get
 *    the table to paste between its markers). */
#include <stddef.h>

#include "check.h"
#include "owt/quantities.h"
#include "owt/sim.h"

static const char *suffix_of(const char *unit)
{
    static const struct {
        const char *unit, *suffix;
    } u[] = {{"s", "_s"},    {"m", "_m"},     {"m/s", "_mps"},     {"m/s^2", "_mps2"}, {"N", "_N"},
             {"N.m", "_Nm"}, {"rad", "_rad"}, {"rad/s", "_radps"}, {"W", "_W"}};
    for (size_t i = 0; i < sizeof u / sizeof u[0]; i++)
        if (!strcmp(u[i].unit, unit))
            return u[i].suffix;
    return NULL;
}

static void check_list(const struct owt_quantity *q, size_t n, size_t struct_size)
{
    for (size_t i = 0; i < n; i++) {
        const char *sfx = suffix_of(q[i].unit);
        size_t ln = strlen(q[i].name), ls = sfx ? strlen(sfx) : 0;
        CHECK_(sfx && ln > ls && !strcmp(q[i].name + ln - ls, sfx), "%s: unit %s", q[i].name,
               q[i].unit);
        CHECK_(q[i].offset + sizeof(double) <= struct_size, "%s: offset", q[i].name);
        CHECK(q[i].desc && q[i].desc[0]);
        CHECK(owt_quantity_find(q, n, q[i].name) == &q[i]);
        char cform[64];
        if (q[i].index >= 0)
            snprintf(cform, sizeof cform, "%s[%d]", q[i].field, q[i].index);
        else
            snprintf(cform, sizeof cform, "%s", q[i].field);
        CHECK_(owt_quantity_find(q, n, cform) == &q[i], "%s: C form %s", q[i].name, cform);
        for (size_t j = 0; j < i; j++) {
            CHECK_(strcmp(q[i].name, q[j].name) != 0, "duplicate name %s", q[i].name);
            CHECK_(q[i].offset != q[j].offset, "%s and %s share an offset", q[i].name, q[j].name);
        }
    }
    CHECK(owt_quantity_find(q, n, "no_such_quantity_m") == NULL);
}

/* The markdown table docs/bus.md must hold. */
static size_t table(char *buf, size_t size)
{
    size_t o = 0;
    o += (size_t)snprintf(buf + o, size - o,
                          "| quantity | C form | unit | direction | meaning |\n"
                          "|---|---|---|---|---|\n");
    for (int dir = 0; dir < 2; dir++) {
        const struct owt_quantity *q = dir ? owt_sim_commands : owt_sim_outputs;
        size_t n = dir ? owt_sim_commands_count : owt_sim_outputs_count;
        for (size_t i = 0; i < n && o < size; i++) {
            char cform[64];
            if (q[i].index >= 0)
                snprintf(cform, sizeof cform, "%s[%d]", q[i].field, q[i].index);
            else
                snprintf(cform, sizeof cform, "%s", q[i].field);
            o +=
                (size_t)snprintf(buf + o, size - o, "| `%s` | `%s` | %s | %s | %s |\n", q[i].name,
                                 cform, q[i].unit, dir ? "rx (command)" : "tx (output)", q[i].desc);
        }
    }
    return o;
}

int main(int argc, char **argv)
{
    static char want[16384], doc[262144];
    size_t nw = table(want, sizeof want);
    if (argc > 1 && !strcmp(argv[1], "--print")) {
        fputs(want, stdout);
        return 0;
    }
    check_list(owt_sim_outputs, owt_sim_outputs_count, sizeof(struct owt_sim_out));
    check_list(owt_sim_commands, owt_sim_commands_count, sizeof(struct owt_sim_cmd));
    CHECK_STR(owt_sim_outputs[0].name, "t_s"); /* sim writes it first, with its own format */

    char path[1024];
    FILE *f = fopen(check_source_path(path, sizeof path, "docs/bus.md"), "rb");
    CHECK_(f != NULL, "%s: cannot open", path);
    size_t nd = f ? fread(doc, 1, sizeof doc - 1, f) : 0;
    if (f)
        fclose(f);
    doc[nd] = 0;
    const char *b = strstr(doc, "<!-- quantities:begin (generated: test_quantities --print) -->\n");
    const char *e = b ? strstr(b, "<!-- quantities:end -->") : NULL;
    CHECK_(b && e, "docs/bus.md: quantities markers missing");
    if (b && e) {
        b = strchr(b, '\n') + 1;
        int same = (size_t)(e - b) == nw && !memcmp(b, want, nw);
        CHECK_(same,
               "docs/bus.md: the quantities table differs from owt/quantities.h; the "
               "table should be:\n%s",
               want);
    }
    return CHECK_DONE();
}
