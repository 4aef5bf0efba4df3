/* aero_fixture.h: the BEM rotor of config/aero.yaml with an optional --set style override,
 * for the aero tests. A bad override or a failed create prints the reason, counts a failed
 * check, and gives NULL. */
#ifndef OWT_TEST_AERO_FIXTURE_H
#define OWT_TEST_AERO_FIXTURE_H

#include <stdio.h>
#include <string.h>

#include "check.h"
#include "owt/aero.h"
#include "owt/cfg.h"

/* *cfg receives the configuration (the caller frees it after the rotor); set: "key=value"
 * (several separated by ';') or NULL. */
static inline struct owt_aero *aero_fixture(struct owt_cfg **cfg, const char *set)
{
    char path[1024];
    struct owt_diag d = {0};
    check_source_path(path, sizeof path, "config/aero.yaml");
    struct owt_aero *a = NULL;
    int rc = owt_cfg_load(path, cfg, &d);
    /* the rotor the references were computed for (the IEA-22 steady states, CCBlade, WISDEM:
     * no shaft tilt, no tower): the aero tests switch config/aero.yaml's tilt, tower shadow
     * and deflected geometry off; a test's own set comes after (test_aero_shadow) */
    static const char *const ref[] = {"shaft_tilt_deg=0", "tower_shadow=false",
                                      "blade_deflection_geometry=false"};
    for (int k = 0; k < 3 && rc == 0; k++)
        rc = owt_cfg_set(*cfg, ref[k], &d);
    for (const char *s = set; rc == 0 && s && *s;) {
        char one[256];
        size_t len = strcspn(s, ";");
        snprintf(one, sizeof one, "%.*s", (int)len, s);
        rc = owt_cfg_set(*cfg, one, &d);
        s += len + (s[len] == ';');
    }
    if (rc == 0)
        rc = owt_aero_create(owt_cfg_root(*cfg), NULL, &a, &d);
    if (rc) {
        char buf[1200];
        fprintf(stderr, "%s\n", owt_diag_format(&d, buf, sizeof buf));
    }
    CHECK_OK(rc);
    return a;
}

#endif
