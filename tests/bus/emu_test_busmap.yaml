# Mapping of tests/bus/emu_test.dbc for the emulator's unit and vcan tests (toy plant).
tx:
  - message: OWT_NacAcc
    signals: {NacAccFA: nacelle_accel_fa_mps2, NacAccSS: nacelle_accel_ss_mps2}
  - message: OWT_TwrBase
    signals: {TwrBaseMomFA: tower_base_moment_fa_Nm, TwrBaseMomSS: tower_base_moment_ss_Nm}
  - message: OWT_State
    phase_ticks: 2
    signals: {NacDispFA: nacelle_disp_fa_m, PitchAct1: "pitch_rad[0]", RotSpd: rotor_speed_radps}
  - message: OWT_Status
    signals: {SimTime: status.t_s, StatusFlags: status.flags_bits, RxRejected: status.rx_rejected_count}
rx:
  - message: CTL_Pitch
    signals: {PitchCmd: pitch_cmd_collective_rad}
  - message: CTL_Damper
    signals: {DamperForceFA: "damper_force_N[0]", DamperForceSS: "damper_force_N[1]"}
sync: CTL_Sync
heartbeat: CTL_Heartbeat
