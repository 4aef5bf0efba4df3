/* quantities.c: the tables of owt/quantities.h, generated from its lists. */
#include "owt/quantities.h"

#include <stdio.h>
#include <string.h>

#include "owt/sim.h"

#define ROW_(T, name, field, i, unit, desc)                                                        \
    {name, #field, i,                                                                              \
     unit, desc,   offsetof(struct T, field) + (size_t)((i) < 0 ? 0 : (i)) * sizeof(double)},
#define ELEMS_1_(T, field, n0, n1, n2, unit, desc) ROW_(T, n0, field, 0, unit, desc)
#define ELEMS_2_(T, field, n0, n1, n2, unit, desc)                                                 \
    ELEMS_1_(T, field, n0, n1, n2, unit, desc) ROW_(T, n1, field, 1, unit, desc)
#define ELEMS_3_(T, field, n0, n1, n2, unit, desc)                                                 \
    ELEMS_2_(T, field, n0, n1, n2, unit, desc) ROW_(T, n2, field, 2, unit, desc)

#define OUT_S_(field, unit, desc) ROW_(owt_sim_out, #field, field, -1, unit, desc)
#define OUT_V_(field, n, n0, n1, n2, unit, desc)                                                   \
    ELEMS_##n##_(owt_sim_out, field, n0, n1, n2, unit, desc)
#define CMD_S_(field, unit, desc) ROW_(owt_sim_cmd, #field, field, -1, unit, desc)
#define CMD_V_(field, n, n0, n1, n2, unit, desc)                                                   \
    ELEMS_##n##_(owt_sim_cmd, field, n0, n1, n2, unit, desc)

const struct owt_quantity owt_sim_outputs[] = {OWT_SIM_OUT_LIST(OUT_S_, OUT_V_)};
const size_t owt_sim_outputs_count = sizeof owt_sim_outputs / sizeof owt_sim_outputs[0];
const struct owt_quantity owt_sim_commands[] = {OWT_SIM_CMD_LIST(CMD_S_, CMD_V_)};
const size_t owt_sim_commands_count = sizeof owt_sim_commands / sizeof owt_sim_commands[0];

const struct owt_quantity *owt_quantity_find(const struct owt_quantity *list, size_t n,
                                             const char *name)
{
    if (!name)
        return NULL;
    for (size_t k = 0; k < n; k++)
        if (!strcmp(list[k].name, name))
            return &list[k];
    /* the C form: "field" for a scalar, "field[i]" for an element */
    for (size_t k = 0; k < n; k++) {
        size_t len = strlen(list[k].field);
        if (strncmp(name, list[k].field, len))
            continue;
        if (list[k].index < 0 && name[len] == '\0')
            return &list[k];
        char want[8];
        snprintf(want, sizeof want, "[%d]", list[k].index);
        if (list[k].index >= 0 && !strcmp(name + len, want))
            return &list[k];
    }
    return NULL;
}
