# busmap.yaml of the paper's configuration (config/paper/paper.yaml steps at 50 ms): the
# mapping of config/busmap.yaml with every 10 ms frame sent every 50 ms step (period_ms: 50;
# the DBC's GenMsgCycleTime of 10 ms is not a whole number of 50 ms ticks), the 100 ms
# status frames every second step. `owt-hil run --config config/paper/paper.yaml` finds it
# through config/paper/bus.yaml.
tx:
  - message: NacAccel
    period_ms: 50
    signals: {NacAccel_FA: nacelle_accel_fa_mps2, NacAccel_SS: nacelle_accel_ss_mps2}
  - message: TwrBaseMom
    period_ms: 50
    signals: {TwrBaseMom_FA: tower_base_moment_fa_Nm, TwrBaseMom_SS: tower_base_moment_ss_Nm}
  - message: MudlineMom
    period_ms: 50
    signals: {MudlineMom_FA: mudline_moment_fa_Nm, MudlineMom_SS: mudline_moment_ss_Nm}
  - message: NacDisp
    period_ms: 50
    signals: {NacDisp_FA: nacelle_disp_fa_m, NacDisp_SS: nacelle_disp_ss_m}
  - message: NacVel
    period_ms: 50
    signals: {NacVel_FA: nacelle_vel_fa_mps, NacVel_SS: nacelle_vel_ss_mps}
  - message: Rotor
    period_ms: 50
    signals: {Rotor_Speed: rotor_speed_radps, Rotor_Azimuth: rotor_azimuth_rad,
              Rotor_GenTorque: gen_torque_Nm}
  - message: PitchAct
    period_ms: 50
    signals: {PitchAct_B1: "pitch_rad[0]", PitchAct_B2: "pitch_rad[1]", PitchAct_B3: "pitch_rad[2]"}
  - message: Environment
    period_ms: 50
    signals: {Env_HubWind: hub_wind_mps, Env_WaveElev: wave_elev_m}
  - message: DamperPos
    period_ms: 50
    signals: {DamperState_Mode: status.damper_mode_index, DamperPos_Stroke_FA: "damper_stroke_m[0]",
              DamperPos_Stroke_SS: "damper_stroke_m[1]"}
  - message: DamperVel
    period_ms: 50
    signals: {DamperVel_FA: "damper_vel_mps[0]", DamperVel_SS: "damper_vel_mps[1]"}
  - message: DamperForce
    period_ms: 50
    signals: {DamperForce_FA: "damper_force_N[0]", DamperForce_SS: "damper_force_N[1]"}
  - message: EmuStatus
    signals: {EmuStatus_Mode: status.mode_code, EmuStatus_SimTime: status.t_s,
              EmuStatus_Faults: status.flags_bits}
  - message: EmuStep
    signals: {EmuStep_Count: status.step_count, EmuStep_Overruns: status.overruns_count}
  - message: EmuRxStat
    signals: {EmuRxStat_Unknown: status.rx_unknown_count, EmuRxStat_BadCrc: status.rx_bad_crc_count,
              EmuRxStat_BadCounter: status.rx_bad_counter_count}
  - message: EmuRxStat2
    signals: {EmuRxStat2_BadLength: status.rx_bad_len_count, EmuRxStat2_Clamped: status.rx_clamped_count,
              EmuRxStat2_TxDropped: status.tx_full_count}
  - message: EmuRxStat3
    signals: {EmuRxStat3_KernelDropped: status.rx_kernel_dropped_count,
              EmuRxStat3_Read: status.rx_read_count, EmuRxStat3_Repeats: status.rx_repeats_count}
rx:
  - message: PitchCmd
    signals: {PitchCmd_Mode: pitch_mode_index, PitchCmd_B1: "pitch_cmd_rad[0]",
              PitchCmd_B2: "pitch_cmd_rad[1]", PitchCmd_B3: "pitch_cmd_rad[2]"}
  - message: DamperCmd
    signals: {DamperCmd_Mode: damper_mode_index, DamperCmd_Force_FA: "damper_force_N[0]",
              DamperCmd_Force_SS: "damper_force_N[1]", DamperCmd_Damping: damper_damp_Nspm}
  - message: GenTorqueCmd
    signals: {GenTorqueCmd_Enable: gen_torque_enable_index, GenTorqueCmd_Torque: gen_torque_Nm}
sync: SYNC
heartbeat: CtlHeartbeat
