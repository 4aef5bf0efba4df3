# busmap_rosco_fd.yaml: config/busmap_discon_fd.yaml with the three frames of the plant sent
# every 50 ms step (tests/ctl/bus_rosco_fd.yaml, tests/ctl/vcan_rosco.sh).
tx:
  - message: EmuStruct
    period_ms: 50
    signals: {DamperState_Mode: status.damper_mode_index,
              NacAccel_FA: nacelle_accel_fa_mps2, NacAccel_SS: nacelle_accel_ss_mps2,
              TwrBaseMom_FA: tower_base_moment_fa_Nm, TwrBaseMom_SS: tower_base_moment_ss_Nm,
              NacDisp_FA: nacelle_disp_fa_m, NacDisp_SS: nacelle_disp_ss_m}
  - message: EmuRotor
    period_ms: 50
    signals: {Rotor_Speed: rotor_speed_radps, Rotor_Azimuth: rotor_azimuth_rad,
              Rotor_GenTorque: gen_torque_Nm, PitchAct_B1: "pitch_rad[0]",
              PitchAct_B2: "pitch_rad[1]", PitchAct_B3: "pitch_rad[2]",
              Env_HubWind: hub_wind_mps, Env_WaveElev: wave_elev_m}
  - message: EmuTurbine
    period_ms: 50
    signals: {GenState_Speed: gen_speed_radps, GenState_PowerMech: gen_power_mech_W,
              GenState_PowerElec: gen_power_elec_W, BladeRootOOP_B1: "blade_root_moop_Nm[0]",
              BladeRootOOP_B2: "blade_root_moop_Nm[1]", BladeRootOOP_B3: "blade_root_moop_Nm[2]",
              BladeRootIP_B1: "blade_root_mip_Nm[0]", BladeRootIP_B2: "blade_root_mip_Nm[1]",
              BladeRootIP_B3: "blade_root_mip_Nm[2]", NacWind_Speed: nacelle_wind_mps,
              NacWind_Dir: nacelle_wind_dir_rad}
  - message: EmuStatus
    period_ms: 1000
    signals: {EmuStatus_Mode: status.mode_code, EmuStatus_SimTime: status.t_s,
              EmuStatus_Faults: status.flags_bits}
rx:
  - message: CtlCmd
    signals: {PitchCmd_Mode: pitch_mode_index, PitchCmd_B1: "pitch_cmd_rad[0]",
              PitchCmd_B2: "pitch_cmd_rad[1]", PitchCmd_B3: "pitch_cmd_rad[2]",
              GenTorqueCmd_Enable: gen_torque_enable_index, GenTorqueCmd_Torque: gen_torque_Nm,
              YawCmd_Rate: yaw_rate_cmd_radps}
sync: SYNC
heartbeat: CtlHeartbeat
