# busmap.yaml: the emulator's mapping between DBC signal names and model quantities
# (docs/bus.md, "Signal mapping"). One file serves can/owt.dbc and can/owt_fd.dbc where the
# signal names match; a firmware's own DBC is used by writing a mapping like this one.
#
#   tx:  messages the emulator sends. signals: DBC signal -> model output (owt/sim.h field
#        name, "field[i]" for arrays) or status quantity (status.*). Optional period_ms
#        (default: the DBC's GenMsgCycleTime) and phase_ticks (default 0, taken modulo the
#        message's period in ticks). The phases below spread the 10 ms frames over the ticks
#        when the step is shorter than 10 ms (at a 10 ms step they all go every tick); the
#        100 ms status frames keep phase 0.
#   rx:  command messages. signals: DBC signal -> command input.
#   sync, heartbeat, boot: the lock-step SYNC, the controller's heartbeat, the emulator's.
# Units convert by the DBC's unit string (deg <-> rad, rpm <-> rad/s, kN.m <-> N.m, ...).
# <Msg>_Counter and <Msg>_CRC are filled and checked by the runtime (owt/e2e.h); they are
# not mapped here.
tx:
  - message: NacAccel
    phase_ticks: 0
    signals: {NacAccel_FA: nacelle_accel_fa_mps2, NacAccel_SS: nacelle_accel_ss_mps2}
  - message: TwrBaseMom
    phase_ticks: 1
    signals: {TwrBaseMom_FA: tower_base_moment_fa_Nm, TwrBaseMom_SS: tower_base_moment_ss_Nm}
  - message: MudlineMom
    phase_ticks: 2
    signals: {MudlineMom_FA: mudline_moment_fa_Nm, MudlineMom_SS: mudline_moment_ss_Nm}
  - message: NacDisp
    phase_ticks: 3
    signals: {NacDisp_FA: nacelle_disp_fa_m, NacDisp_SS: nacelle_disp_ss_m}
  - message: NacVel
    phase_ticks: 4
    signals: {NacVel_FA: nacelle_vel_fa_mps, NacVel_SS: nacelle_vel_ss_mps}
  - message: Rotor
    phase_ticks: 5
    signals: {Rotor_Speed: rotor_speed_radps, Rotor_Azimuth: rotor_azimuth_rad,
              Rotor_GenTorque: gen_torque_Nm}
  - message: PitchAct
    phase_ticks: 6
    signals: {PitchAct_B1: "pitch_rad[0]", PitchAct_B2: "pitch_rad[1]", PitchAct_B3: "pitch_rad[2]"}
  - message: Environment
    phase_ticks: 7
    signals: {Env_HubWind: hub_wind_mps, Env_WaveElev: wave_elev_m}
  - message: DamperPos
    phase_ticks: 8
    signals: {DamperState_Mode: status.damper_mode_index, DamperPos_Stroke_FA: "damper_stroke_m[0]",
              DamperPos_Stroke_SS: "damper_stroke_m[1]"}
  - message: DamperVel
    phase_ticks: 9
    signals: {DamperVel_FA: "damper_vel_mps[0]", DamperVel_SS: "damper_vel_mps[1]"}
  - message: DamperForce
    phase_ticks: 10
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
  - message: EmuHeartbeat    # boot-up/heartbeat (docs/bus.md 4.5): also sent at start and end
    signals: {EmuHeartbeat_State: status.emu_state_code,
              EmuHeartbeat_Version: status.matrix_version_code}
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
boot: EmuHeartbeat
