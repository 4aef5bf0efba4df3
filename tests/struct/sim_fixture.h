/* sim_fixture.h: the simulator of config/default.yaml with --set style overrides, for the
 * structural tests. A bad override or a failed create prints the reason and gives NULL. */
#ifndef OWT_TEST_SIM_FIXTURE_H
#define OWT_TEST_SIM_FIXTURE_H

#include <stdio.h>
#include <string.h>

#include "check.h"
#include "owt/cfg.h"
#include "owt/err.h"
#include "owt/simulator.h"

/* sets: NULL-terminated "key=value" list (or NULL); o: NULL for the defaults. */
static inline struct owt_sim *sim_fixture(const char *const *sets, const struct owt_sim_opts *o)
{
    char path[1024], msg[1200];
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    struct owt_cfg *c = NULL;
    check_source_path(path, sizeof path, "config/default.yaml");
    if (owt_cfg_load(path, &c, &d)) {
        fprintf(stderr, "%s\n", owt_diag_format(&d, msg, sizeof msg));
        return NULL;
    }
    for (int k = 0; sets && sets[k]; k++)
        if (owt_cfg_set(c, sets[k], &d)) {
            fprintf(stderr, "%s: %s\n", sets[k], owt_diag_format(&d, msg, sizeof msg));
            owt_cfg_free(&c);
            return NULL;
        }
    struct owt_sim *s = NULL;
    if (owt_sim_create(owt_cfg_root(c), o, &s, &d))
        fprintf(stderr, "sim: %s\n", owt_diag_format(&d, msg, sizeof msg));
    owt_cfg_free(&c);
    return s;
}

#endif
