/* app_bus_files.c: the dbc and busmap keys of a bus settings file (app_bus_files.h). */
#include "app_bus_files.h"

#define T_ struct app_bus_files
static const struct owt_cfg_field bus_files_req[] = {
    OWT_CFG_PATH(T_, "dbc", dbc, OWT_CFG_REQUIRED),
    OWT_CFG_PATH(T_, "busmap", busmap, OWT_CFG_REQUIRED),
};
static const struct owt_cfg_field bus_files_opt[] = {
    OWT_CFG_PATH(T_, "dbc", dbc, OWT_CFG_OPTIONAL),
    OWT_CFG_PATH(T_, "busmap", busmap, OWT_CFG_OPTIONAL),
};
#undef T_

int app_bus_files_read(const struct owt_cfg_node *bus_root, int required, struct app_bus_files *f,
                       struct owt_diag *d)
{
    f->dbc[0] = f->busmap[0] = '\0';
    return required ? owt_cfg_read_fields(bus_root, OWT_CFG_TABLE(bus_files_req), f, d)
                    : owt_cfg_read_fields(bus_root, OWT_CFG_TABLE(bus_files_opt), f, d);
}
