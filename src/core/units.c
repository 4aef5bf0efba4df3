/* units.c: the unit table of owt/units.h. */
#include "owt/units.h"

#include <string.h>
#include <strings.h>

#include "owt/err.h"

#define PI_ 3.14159265358979323846
#define DEG_PER_RAD (180.0 / PI_)

/* DBC physical units per SI unit, by SI unit (the suffix of the quantity name). */
static const struct {
    const char *si, *dbc;
    double k;
} units[] = {
    {"rad", "rad", 1},
    {"rad", "deg", DEG_PER_RAD},
    {"rad", "Deg", DEG_PER_RAD},
    {"rad", "\xc2\xb0", DEG_PER_RAD},
    {"rad", "\xb0", DEG_PER_RAD},
    {"radps", "rad/s", 1},
    {"radps", "rpm", 30.0 / PI_},
    {"radps", "RPM", 30.0 / PI_},
    {"radps", "Rpm", 30.0 / PI_},
    {"radps", "r/min", 30.0 / PI_},
    {"radps", "1/min", 30.0 / PI_},
    {"radps", "deg/s", DEG_PER_RAD},
    {"radps", "\xc2\xb0/s", DEG_PER_RAD},
    {"radps", "\xb0/s", DEG_PER_RAD},
    {"Nm", "Nm", 1},
    {"Nm", "N.m", 1},
    {"Nm", "N*m", 1},
    {"Nm", "N\xc2\xb7m", 1},
    {"Nm", "kNm", 1e-3},
    {"Nm", "kN.m", 1e-3},
    {"Nm", "MNm", 1e-6},
    {"Nm", "MN.m", 1e-6},
    {"N", "N", 1},
    {"N", "kN", 1e-3},
    {"N", "MN", 1e-6},
    {"mps2", "m/s^2", 1},
    {"mps2", "m/s2", 1},
    {"mps2", "m/s\xc2\xb2", 1},
    {"mps2", "mm/s^2", 1e3},
    {"mps2", "g", 1.0 / 9.80665},
    {"mps2", "mg", 1000.0 / 9.80665},
    {"mps", "m/s", 1},
    {"mps", "mm/s", 1e3},
    {"mps", "km/h", 3.6},
    {"m", "m", 1},
    {"m", "mm", 1e3},
    {"m", "cm", 1e2},
    {"s", "s", 1},
    {"s", "ms", 1e3},
    {"W", "W", 1},
    {"W", "kW", 1e-3},
    {"W", "MW", 1e-6},
    {"us", "us", 1},
    {"us", "\xc2\xb5s", 1},
    {"us", "ms", 1e-3},
    {"Nspm", "N.s/m", 1},
    {"Nspm", "Ns/m", 1},
    {"Nspm", "kN.s/m", 1e-3},
};

const char *owt_unit_si_of(const char *quantity)
{
    /* longest first where one suffix ends another (_mps2/_mps, _radps/_rad, _Nm/_m) */
    static const char *const suf[] = {"_radps", "_rad", "_Nspm", "_Nm", "_N", "_mps2",
                                      "_mps",   "_m",   "_us",   "_s",  "_W", NULL};
    size_t bl = strcspn(quantity, "["); /* "pitch_rad[0]": the unit precedes the index */
    for (const char *const *s = suf; *s; s++) {
        size_t sl = strlen(*s);
        if (bl > sl && !strncmp(quantity + bl - sl, *s, sl))
            return *s + 1;
    }
    return "";
}

int owt_unit_factor(const char *quantity, const char *dbc_unit, double *k)
{
    const char *si = owt_unit_si_of(quantity);
    if (!dbc_unit[0] || !si[0] || !strcmp(si, dbc_unit)) {
        *k = 1;
        return 0;
    }
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
        if (!strcmp(units[i].si, si) && !strcmp(units[i].dbc, dbc_unit)) {
            *k = units[i].k;
            return 0;
        }
    /* words, not prefixed symbols (mN and MN differ): any case */
    if (!strcmp(si, "radps") && !strcasecmp(dbc_unit, "rpm")) {
        *k = 30.0 / PI_;
        return 0;
    }
    if (!strcmp(si, "rad") && (!strcasecmp(dbc_unit, "deg") || !strcasecmp(dbc_unit, "degree") ||
                               !strcasecmp(dbc_unit, "degrees"))) {
        *k = DEG_PER_RAD;
        return 0;
    }
    if (!strcmp(si, "radps") && !strcasecmp(dbc_unit, "deg/s")) {
        *k = DEG_PER_RAD;
        return 0;
    }
    return OWT_E_UNIT;
}
