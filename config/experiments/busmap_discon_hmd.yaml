# Mapping of the ROSCO / tower damper comparison (rosco_td.yaml): config/busmap_discon.yaml
# with the damper frames owt-ctl's hybrid mass damper needs, all sent every 50 ms step.
tx:
  - message: NacAccel
    period_ms: 50
    signals: {NacAccel_FA: nacelle_accel_fa_mps2, NacAccel_SS: nacelle_accel_ss_mps2}
  - message: NacDisp
    period_ms: 50
    signals: {NacDisp_FA: nacelle_disp_fa_m, NacDisp_SS: nacelle_disp_ss_m}
  - message: TwrBaseMom
    period_ms: 50
    signals: {TwrBaseMom_FA: tower_base_moment_fa_Nm, TwrBaseMom_SS: tower_base_moment_ss_Nm}
  - message: DamperPos
    period_ms: 50
    signals: {DamperState_Mode: status.damper_mode_index, DamperPos_Stroke_FA: "damper_stroke_m[0]",
              DamperPos_Stroke_SS: "damper_stroke_m[1]"}
  - message: DamperVel
    period_ms: 50
    signals: {DamperVel_FA: "damper_vel_mps[0]", DamperVel_SS: "damper_vel_mps[1]"}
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
  - message: GenState
    period_ms: 50
    signals: {GenState_Speed: gen_speed_radps, GenState_PowerMech: gen_power_mech_W,
              GenState_PowerElec: gen_power_elec_W}
  - message: BladeRootOOP
    period_ms: 50
    signals: {BladeRootOOP_B1: "blade_root_moop_Nm[0]", BladeRootOOP_B2: "blade_root_moop_Nm[1]",
              BladeRootOOP_B3: "blade_root_moop_Nm[2]"}
  - message: NacWind
    period_ms: 50
    signals: {NacWind_Speed: nacelle_wind_mps, NacWind_Dir: nacelle_wind_dir_rad}
  - message: EmuStatus
    period_ms: 1000
    signals: {EmuStatus_Mode: status.mode_code, EmuStatus_SimTime: status.t_s,
              EmuStatus_Faults: status.flags_bits}
rx:
  - message: PitchCmd
    signals: {PitchCmd_Mode: pitch_mode_index, PitchCmd_B1: "pitch_cmd_rad[0]",
              PitchCmd_B2: "pitch_cmd_rad[1]", PitchCmd_B3: "pitch_cmd_rad[2]"}
  - message: DamperCmd
    signals: {DamperCmd_Mode: damper_mode_index, DamperCmd_Force_FA: "damper_force_N[0]",
              DamperCmd_Force_SS: "damper_force_N[1]", DamperCmd_Damping: damper_damp_Nspm}
  - message: GenTorqueCmd
    signals: {GenTorqueCmd_Enable: gen_torque_enable_index, GenTorqueCmd_Torque: gen_torque_Nm}
  - message: YawCmd
    signals: {YawCmd_Rate: yaw_rate_cmd_radps}
sync: SYNC
heartbeat: CtlHeartbeat
