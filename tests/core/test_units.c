/* test_units.c: the one unit table (owt/units.h): SI suffixes, aliases, empty and
 * dimensionless units, the error code for a unit that does not convert. */
#include "check.h"
#include "owt/err.h"
#include "owt/units.h"

int main(void)
{
    double k = 0;
    CHECK_STR(owt_unit_si_of("nacelle_accel_fa_mps2"), "mps2");
    CHECK_STR(owt_unit_si_of("nacelle_vel_fa_mps"), "mps");
    CHECK_STR(owt_unit_si_of("rotor_speed_radps"), "radps");
    CHECK_STR(owt_unit_si_of("pitch_rad[1]"), "rad");
    CHECK_STR(owt_unit_si_of("tower_base_moment_fa_Nm"), "Nm");
    CHECK_STR(owt_unit_si_of("status.late_max_us"), "us");
    CHECK_STR(owt_unit_si_of("status.mode_code"), "");
    CHECK_STR(owt_unit_si_of("damper_mode_index"), "");
    CHECK_OK(owt_unit_factor("pitch1_rad", "deg", &k));
    CHECK_NEAR(k, 57.29577951308232, 0);
    CHECK_OK(owt_unit_factor("pitch1_rad", "\xc2\xb0", &k)); /* ° in UTF-8 */
    CHECK_NEAR(k, 57.29577951308232, 0);
    CHECK_OK(owt_unit_factor("pitch1_rad", "\xb0", &k)); /* ° in Latin-1 */
    CHECK_OK(owt_unit_factor("rotor_speed_radps", "RPM", &k));
    CHECK_NEAR(k, 9.549296585513721, 0);
    CHECK_OK(owt_unit_factor("rotor_speed_radps", "rpm", &k));
    CHECK_OK(owt_unit_factor("tower_base_moment_fa_Nm", "kN.m", &k));
    CHECK_NEAR(k, 1e-3, 0);
    CHECK_OK(owt_unit_factor("tower_base_moment_fa_Nm", "MNm", &k));
    CHECK_NEAR(k, 1e-6, 0);
    CHECK_OK(owt_unit_factor("hub_wind_mps", "km/h", &k));
    CHECK_NEAR(k, 3.6, 0);
    CHECK_OK(owt_unit_factor("nacelle_accel_fa_mps2", "g", &k));
    CHECK_NEAR(k, 1 / 9.80665, 1e-15);
    CHECK_OK(owt_unit_factor("rotor_power_W", "MW", &k));
    CHECK_NEAR(k, 1e-6, 0);
    k = 0;
    CHECK_OK(owt_unit_factor("rotor_power_W", "", &k)); /* no unit in the DBC: SI */
    CHECK_NEAR(k, 1, 0);
    k = 0;
    CHECK_OK(owt_unit_factor("damper_mode_index", "whatever", &k)); /* dimensionless */
    CHECK_NEAR(k, 1, 0);
    k = 7;
    CHECK_EQ_I64(owt_unit_factor("pitch1_rad", "m", &k), OWT_E_UNIT);
    CHECK_NEAR(k, 7, 0); /* untouched */
    CHECK_EQ_I64(owt_unit_factor("rotor_thrust_N", "N.m", &k), OWT_E_UNIT);
    return CHECK_DONE();
}
