/* paths.h: where the programs find the project's own data files (the default configuration
 * under config/, the CAN matrices under can/) when the user names none.
 *
 * Search order for a relative name such as "config/default.yaml" or "can/owt.dbc":
 *   1. $OWT_DATA_ROOT/<rel>, when that variable is set;
 *   2. ./<rel>: the working directory (running inside the source tree);
 *   3. <directory of the executable>/../share/owt-hil/<rel>: an installed tree
 *      (`cmake --install build --prefix P` puts the programs in P/bin and the data in
 *      P/share/owt-hil);
 *   4. <directory of the executable>/../<rel>: the build folder build/ inside the source tree.
 * No path is compiled in, so an installed copy works without the source tree. */
#ifndef OWT_PATHS_H
#define OWT_PATHS_H

#include <stddef.h>

/* Fill buf with the first readable candidate for rel and return 0; when none is readable,
 * copy rel itself into buf (so the caller's "cannot open" names what was looked for) and
 * return OWT_E_NOTFOUND. rel must be relative. */
int owt_data_find(const char *rel, char *buf, size_t size);

#endif
