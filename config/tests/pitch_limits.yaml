# Pitch rate and pitch limits respected (docs/testing-firmware.md): the turbine starts at the
# 25 m/s operating pitch (21.92 deg, config/default.yaml) in 11 m/s wind (config/wind.yaml),
# so the controller's pitch schedule (ctl.pitch.law schedule, config/iea22/steady_state.csv)
# asks for a large pitch change at once. The pitch command and the blade pitch must move at
# no more than the 2 deg/s rate limit (measured over 1 s: one step of the 0.002 deg CAN
# resolution would read as 0.2 deg/s over 10 ms) and stay inside [-4.01, 89.95] deg, and
# the command must reach the schedule's pitch (at 6 s; 8 s of simulated time keep the
# ctest over vcan short).
procedure:
  name: pitch_limits
  duration_s: 8.0
  set: ["simulation.use_aero=true"]
  ctl_set: ["ctl.pitch.law=schedule"]
  steps:
    - at_s: 0.05                 # the first command frame comes after step 0 (before: nan);
      expect:                    # rate(x, 1 s) reads 0 until 1 s of the window has passed
        - "abs(rate(PitchCmd_B1, 1 s)) <= 2.01 deg/s always"
        - "abs(rate(pitch1_rad, 1 s)) <= 2.01 deg/s always"
        - "PitchCmd_B1 >= -4.02 deg and PitchCmd_B1 <= 89.96 deg always"
        - "pitch1_rad >= -4.02 deg and pitch1_rad <= 89.96 deg always"
        - "abs(rate(PitchCmd_B1, 1 s)) > 1.9 deg/s within 1.5 s"
        - "PitchCmd_B1 < 10 deg within 7 s"
        - "pitch1_rad < 10 deg within 7 s"
