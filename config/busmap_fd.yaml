# busmap_fd.yaml: the mapping of config/busmap.yaml for the CAN FD matrix can/owt_fd.dbc:
# the same signal names packed in fewer, larger frames (docs/bus.md 1.2). Use it with
# config/bus_fd.yaml and `owt-hil run --fd`.
tx:
  - message: EmuStruct
    signals: {DamperState_Mode: status.damper_mode_index,
              NacAccel_FA: nacelle_accel_fa_mps2, NacAccel_SS: nacelle_accel_ss_mps2,
              TwrBaseMom_FA: tower_base_moment_fa_Nm, TwrBaseMom_SS: tower_base_moment_ss_Nm,
              MudlineMom_FA: mudline_moment_fa_Nm, MudlineMom_SS: mudline_moment_ss_Nm,
              NacDisp_FA: nacelle_disp_fa_m, NacDisp_SS: nacelle_disp_ss_m,
              NacVel_FA: nacelle_vel_fa_mps, NacVel_SS: nacelle_vel_ss_mps,
              DamperPos_Stroke_FA: "damper_stroke_m[0]", DamperPos_Stroke_SS: "damper_stroke_m[1]",
              DamperVel_FA: "damper_vel_mps[0]", DamperVel_SS: "damper_vel_mps[1]",
              DamperForce_FA: "damper_force_N[0]", DamperForce_SS: "damper_force_N[1]"}
  - message: EmuRotor
    phase_ticks: 5
    signals: {Rotor_Speed: rotor_speed_radps, Rotor_Azimuth: rotor_azimuth_rad,
              Rotor_GenTorque: gen_torque_Nm, PitchAct_B1: "pitch_rad[0]",
              PitchAct_B2: "pitch_rad[1]", PitchAct_B3: "pitch_rad[2]",
              Env_HubWind: hub_wind_mps, Env_WaveElev: wave_elev_m}
  - message: EmuStatus
    signals: {EmuStatus_Mode: status.mode_code, EmuStatus_SimTime: status.t_s,
              EmuStep_Count: status.step_count, EmuStatus_Faults: status.flags_bits,
              EmuStep_Overruns: status.overruns_count, EmuRxStat_Unknown: status.rx_unknown_count,
              EmuRxStat_BadCrc: status.rx_bad_crc_count, EmuRxStat_BadCounter: status.rx_bad_counter_count,
              EmuRxStat2_BadLength: status.rx_bad_len_count, EmuRxStat2_Clamped: status.rx_clamped_count,
              EmuRxStat2_TxDropped: status.tx_full_count,
              EmuRxStat3_KernelDropped: status.rx_kernel_dropped_count,
              EmuRxStat3_Read: status.rx_read_count, EmuRxStat3_Repeats: status.rx_repeats_count}
  - message: EmuHeartbeat    # boot-up/heartbeat (docs/bus.md 4.5): also sent at start and end
    signals: {EmuHeartbeat_State: status.emu_state_code,
              EmuHeartbeat_Version: status.matrix_version_code}
rx:
  - message: CtlCmd
    signals: {PitchCmd_Mode: pitch_mode_index, PitchCmd_B1: "pitch_cmd_rad[0]",
              PitchCmd_B2: "pitch_cmd_rad[1]", PitchCmd_B3: "pitch_cmd_rad[2]",
              DamperCmd_Mode: damper_mode_index, DamperCmd_Force_FA: "damper_force_N[0]",
              DamperCmd_Force_SS: "damper_force_N[1]", DamperCmd_Damping: damper_damp_Nspm,
              GenTorqueCmd_Enable: gen_torque_enable_index, GenTorqueCmd_Torque: gen_torque_Nm,
              YawCmd_Rate: yaw_rate_cmd_radps}
sync: SYNC
heartbeat: CtlHeartbeat
boot: EmuHeartbeat
