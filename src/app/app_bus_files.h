/* app_bus_files.h: the DBC and the mapping a bus settings file names. */
#ifndef APP_BUS_FILES_H
#define APP_BUS_FILES_H

#include <limits.h>

#include "owt/cfg.h"

/* The DBC and the mapping a bus settings file names (keys dbc, busmap: paths relative to
 * the file), read by one field table for every command that reads a bus file (run, resim,
 * sweep, test). required: OWT_CFG_REQUIRED, or OWT_CFG_OPTIONAL (an absent key gives ""). */
struct app_bus_files {
    char dbc[PATH_MAX], busmap[PATH_MAX];
};
int app_bus_files_read(const struct owt_cfg_node *bus_root, int required, struct app_bus_files *f,
                       struct owt_diag *d);

#endif
