# busmap_discon.yaml: the mapping of a Bladed-interface (DISCON) controller on the classic
# matrix can/owt.dbc (owt-discon, `owt-hil sim --discon`; docs/controllers.md): what a
# turbine controller reads (generator speed and power, pitch, blade-root moments, tower-top
# accelerations, nacelle anemometer and vane, rotor azimuth), what it demands (pitch,
# generator torque, yaw rate), and the frames the metrics of the runs use. Every message is
# due every step (the lock-step answer); the emulator with config/bus_discon.yaml.
tx:
  - message: NacAccel
    signals: {NacAccel_FA: nacelle_accel_fa_mps2, NacAccel_SS: nacelle_accel_ss_mps2}
  - message: TwrBaseMom
    signals: {TwrBaseMom_FA: tower_base_moment_fa_Nm, TwrBaseMom_SS: tower_base_moment_ss_Nm}
  - message: NacDisp
    signals: {NacDisp_FA: nacelle_disp_fa_m, NacDisp_SS: nacelle_disp_ss_m}
  - message: Rotor
    signals: {Rotor_Speed: rotor_speed_radps, Rotor_Azimuth: rotor_azimuth_rad,
              Rotor_GenTorque: gen_torque_Nm}
  - message: PitchAct
    signals: {PitchAct_B1: "pitch_rad[0]", PitchAct_B2: "pitch_rad[1]", PitchAct_B3: "pitch_rad[2]"}
  - message: Environment
    signals: {Env_HubWind: hub_wind_mps, Env_WaveElev: wave_elev_m}
  - message: GenState
    signals: {GenState_Speed: gen_speed_radps, GenState_PowerMech: gen_power_mech_W,
              GenState_PowerElec: gen_power_elec_W}
  - message: BladeRootOOP
    signals: {BladeRootOOP_B1: "blade_root_moop_Nm[0]", BladeRootOOP_B2: "blade_root_moop_Nm[1]",
              BladeRootOOP_B3: "blade_root_moop_Nm[2]"}
  - message: BladeRootIP
    signals: {BladeRootIP_B1: "blade_root_mip_Nm[0]", BladeRootIP_B2: "blade_root_mip_Nm[1]",
              BladeRootIP_B3: "blade_root_mip_Nm[2]"}
  - message: NacWind
    signals: {NacWind_Speed: nacelle_wind_mps, NacWind_Dir: nacelle_wind_dir_rad}
  - message: EmuStatus
    period_ms: 1000
    signals: {EmuStatus_Mode: status.mode_code, EmuStatus_SimTime: status.t_s,
              EmuStatus_Faults: status.flags_bits}
  - message: EmuHeartbeat    # boot-up/heartbeat (docs/bus.md 4.5): also sent at start and end
    signals: {EmuHeartbeat_State: status.emu_state_code,
              EmuHeartbeat_Version: status.matrix_version_code}
rx:
  - message: PitchCmd
    signals: {PitchCmd_Mode: pitch_mode_index, PitchCmd_B1: "pitch_cmd_rad[0]",
              PitchCmd_B2: "pitch_cmd_rad[1]", PitchCmd_B3: "pitch_cmd_rad[2]"}
  - message: GenTorqueCmd
    signals: {GenTorqueCmd_Enable: gen_torque_enable_index, GenTorqueCmd_Torque: gen_torque_Nm}
  - message: YawCmd
    signals: {YawCmd_Rate: yaw_rate_cmd_radps}
sync: SYNC
heartbeat: CtlHeartbeat
boot: EmuHeartbeat
