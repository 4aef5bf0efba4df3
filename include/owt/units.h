/* units.h: the one table of unit conversions between a DBC's units and the model's SI
 * quantities (used by the emulator's mapping, owt-ctl's link and the experiment logger).
 *
 * A quantity's SI unit is the suffix of its name (owt/quantities.h and the status names):
 * _rad, _radps, _m, _mps, _mps2, _N, _Nm, _Nspm, _W, _s, _us; a name with another suffix
 * (_index, _count, _bits, _bit, _code) is dimensionless. "pitch_rad[0]" has the suffix of
 * "pitch_rad". Degrees, rpm and kN·m exist only here and at parsing (docs/dev.md). */
#ifndef OWT_UNITS_H
#define OWT_UNITS_H

/* The SI unit of a quantity name: "rad", "mps2", ... or "" when dimensionless. */
const char *owt_unit_si_of(const char *quantity);

/* *k = DBC value per SI value for a signal in dbc_unit carrying quantity (DBC = SI * k).
 * An empty DBC unit, or a dimensionless quantity, is taken as the SI unit itself (k = 1).
 * Unit spellings are matched exactly, with aliases for the usual variants ("N.m"/"Nm",
 * "deg"/"°" in UTF-8 or Latin-1, "rpm"/"RPM"/"r/min", "m/s^2"/"m/s2"/"m/s²"). Returns 0, or
 * OWT_E_UNIT when dbc_unit does not convert to the quantity's SI unit (*k untouched). */
int owt_unit_factor(const char *quantity, const char *dbc_unit, double *k);

#endif
