/* quantities.h: the one list of the plant's outputs and commands.
 *
 * Every output a model step produces and every command it takes is one row here: the C field
 * of struct owt_sim_out / struct owt_sim_cmd (owt/sim.h, generated from these lists), its
 * name in time series (CSV columns of `sim`, `experiment`) and in the bus mapping
 * (busmap.yaml), its SI unit and a description. The mapping code, the CSV writers and the
 * table of mappable quantities in docs/bus.md come from (or are checked against) these lists;
 * a quantity is named nowhere else.
 *
 *   S(field, unit, description)                 one double; its name is the field's
 *   V(field, n, name0, name1, name2, unit, description)
 *                                               an array of n doubles (n <= 3); element i
 *                                               is named name_i (the C form "field[i]" is
 *                                               accepted as an alias in mappings)
 * Units are written as in a DBC ("m/s^2", "N.m"). */
#ifndef OWT_QUANTITIES_H
#define OWT_QUANTITIES_H

#include <stddef.h>

#define OWT_SIM_OUT_LIST(S, V)                                                                     \
    S(t_s, "s", "simulated time at the end of the step")                                           \
    S(nacelle_disp_fa_m, "m", "nacelle (tower-top) displacement, fore-aft")                        \
    S(nacelle_disp_ss_m, "m", "nacelle (tower-top) displacement, side-side")                       \
    S(nacelle_vel_fa_mps, "m/s", "nacelle velocity, fore-aft")                                     \
    S(nacelle_vel_ss_mps, "m/s", "nacelle velocity, side-side")                                    \
    S(nacelle_accel_fa_mps2, "m/s^2", "nacelle acceleration fore-aft, as an accelerometer reads")  \
    S(nacelle_accel_ss_mps2, "m/s^2", "nacelle acceleration side-side, as an accelerometer reads") \
    S(tower_base_moment_fa_Nm, "N.m", "tower-base (+15 m) bending moment, fore-aft, force sum")    \
    S(tower_base_moment_ss_Nm, "N.m", "tower-base (+15 m) bending moment, side-side, force sum")   \
    S(mudline_moment_fa_Nm, "N.m", "monopile bending moment at the mudline, fore-aft")             \
    S(mudline_moment_ss_Nm, "N.m", "monopile bending moment at the mudline, side-side")            \
    S(rotor_speed_radps, "rad/s", "rotor speed")                                                   \
    S(rotor_azimuth_rad, "rad", "rotor azimuth of blade 1, 0 = up")                                \
    V(pitch_rad, 3, "pitch1_rad", "pitch2_rad", "pitch3_rad", "rad",                               \
      "blade pitch, actual (pitch actuator output), positive to feather")                          \
    S(hub_wind_mps, "m/s", "free wind speed at the hub")                                           \
    S(wave_elev_m, "m", "wave elevation at the monopile")                                          \
    V(damper_stroke_m, 2, "damper_stroke_fa_m", "damper_stroke_ss_m", NULL, "m",                   \
      "nacelle damper stroke (mass relative to the nacelle), fore-aft / side-side")                \
    V(damper_vel_mps, 2, "damper_vel_fa_mps", "damper_vel_ss_mps", NULL, "m/s",                    \
      "nacelle damper stroke rate, fore-aft / side-side")                                          \
    V(damper_force_N, 2, "damper_force_fa_N", "damper_force_ss_N", NULL, "N",                      \
      "damper actuator force applied (on the mass; reaction on the nacelle)")                      \
    V(soil_reaction_mudline_N, 2, "soil_force_fa_N", "soil_force_ss_N", NULL, "N",                 \
      "soil reaction of the embedded pile, fore-aft / side-side")                                  \
    S(rotor_thrust_N, "N", "aerodynamic rotor thrust")                                             \
    S(rotor_torque_Nm, "N.m", "aerodynamic rotor torque")                                          \
    S(rotor_power_W, "W", "aerodynamic rotor power")                                               \
    S(gen_torque_Nm, "N.m", "generator torque applied")                                            \
    S(gen_speed_radps, "rad/s", "generator speed (direct drive: the rotor speed)")                 \
    S(gen_power_mech_W, "W", "generator shaft (mechanical) power, torque applied * speed")         \
    S(gen_power_elec_W, "W",                                                                       \
      "generator electrical power, aero.gen_efficiency_ratio * shaft power")                       \
    V(blade_root_moop_Nm, 3, "blade1_root_moop_Nm", "blade2_root_moop_Nm", "blade3_root_moop_Nm",  \
      "N.m", "blade-root out-of-plane bending moment, aerodynamic part, +downwind")                \
    V(blade_root_mip_Nm, 3, "blade1_root_mip_Nm", "blade2_root_mip_Nm", "blade3_root_mip_Nm",      \
      "N.m", "blade-root in-plane bending moment, aerodynamic part, + driving the rotor")          \
    S(nacelle_wind_mps, "m/s", "nacelle anemometer wind speed (the free hub wind)")                \
    S(nacelle_wind_dir_rad, "rad", "nacelle vane: wind direction relative to the rotor axis (0)")

/* Commands a step takes (struct owt_sim_cmd; which are valid: OWT_CMD_* flags). */
#define OWT_SIM_CMD_LIST(S, V)                                                                     \
    V(pitch_cmd_rad, 3, "pitch1_cmd_rad", "pitch2_cmd_rad", "pitch3_cmd_rad", "rad",               \
      "blade pitch demand per blade, positive to feather")                                         \
    V(damper_force_N, 2, "damper_force_fa_N", "damper_force_ss_N", NULL, "N",                      \
      "damper actuator force demand on the damper mass (reaction -F on the nacelle)")              \
    S(gen_torque_Nm, "N.m", "generator torque demand")                                             \
    S(yaw_rate_cmd_radps, "rad/s", "nacelle yaw rate demand (accepted; the plant has no yaw DOF)")

/* One element of a list: a scalar or one element of an array field. */
struct owt_quantity {
    const char *name;  /* CSV column / mapping name, e.g. "pitch1_rad" */
    const char *field; /* C field, e.g. "pitch_rad" */
    int index;         /* element of an array field, -1 for a scalar */
    const char *unit;  /* SI unit as a DBC writes it */
    const char *desc;
    size_t offset; /* of the double in struct owt_sim_out / owt_sim_cmd */
};

extern const struct owt_quantity owt_sim_outputs[];
extern const size_t owt_sim_outputs_count;
extern const struct owt_quantity owt_sim_commands[];
extern const size_t owt_sim_commands_count;

/* Look a quantity up by its name or its C form "field" / "field[i]"; NULL when unknown. */
const struct owt_quantity *owt_quantity_find(const struct owt_quantity *list, size_t n,
                                             const char *name);

#endif
