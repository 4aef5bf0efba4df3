# Built to pass: every action of docs/testing-firmware.md in a list of procedures
# (tests/app/procedure.py checks each verdict, deciding time and value; actions_fail.yaml is
# the same built to fail). Enumeration labels from the DBC's VAL_ tables (Force, safe).
procedures:
  - name: corrupt_commands
    duration_s: 2.0
    steps:
      - at_s: 0
        expect: ["DamperState_Mode == Force within 0.2 s"]
      - at_s: 0.5
        actions: [corrupt_commands]
        expect: ["DamperState_Mode == safe within 0.52 s", "EmuRxStat_BadCrc > 0 within 0.2 s"]
      - at_s: 1.5
        actions: [clear_corruption]
        expect: ["DamperState_Mode == Force within 0.05 s"]
  - name: corrupt_heartbeat
    duration_s: 1.5
    steps:
      - at_s: 0.5
        actions: [corrupt_heartbeat]
        expect: ["watchdog == 1 within 0.52 s"]
  - name: override_and_grid_loss
    duration_s: 1.5
    set: ["simulation.use_aero=true"]
    steps:
      - at_s: 0
        expect: ["gen_torque_Nm > 1 MN*m within 0.05 s"]
      - at_s: 0.5
        actions: [{override: "nacelle_accel_fa_mps2=0.3"}, grid_loss]
        expect: ["NacAccel_FA == 0.3 within 0.02 s", "Rotor_GenTorque == 0 within 0.02 s"]
      - at_s: 1.0
        actions: [{release: nacelle_accel_fa_mps2}, grid_restore]
        expect: ["NacAccel_FA != 0.3 within 0.02 s", "gen_torque_Nm > 1 MN*m within 0.02 s"]
  - name: fault_on_when_and_clear
    duration_s: 2.5
    ctl_set: ["ctl.input_freeze_s=0.2"]
    steps:
      - when: "t_s >= 0.5"
        actions: [{fault: "freeze:nacelle_accel_fa_mps2"}]
        expect: ["std(NacAccel_FA, 0.1 s) == 0 over 0.15..0.9",
                 "CtlHeartbeat_State == Fault within 0.25 s"]
      - at_s: 1.5
        actions: [{clear_fault: "freeze:nacelle_accel_fa_mps2"}]
        expect: ["std(NacAccel_FA, 0.1 s) > 0 within 0.05 s", "DamperState_Mode == Force within 0.1 s"]
  - name: frame_and_sensor_faults
    duration_s: 1.5
    steps:
      - at_s: 0.2
        actions: [{fault: "drop:NacAccel,every=2"}, {fault: "delay:TwrBaseMom,ticks=3"},
                  {fault: "repeat:NacDisp"}, {fault: "corrupt:NacVel"},
                  {fault: "noise:nacelle_vel_fa_mps,sigma=0.1"},
                  {fault: "bias:nacelle_disp_ss_m,value=0.5"}]
        expect: ["watchdog == 0 always", "NacDisp_SS > 0.4 within 0.02 s",
                 "std(nacelle_vel_fa_mps, 0.2 s) > 0.05 within 0.3 s"]
  - name: damper_sign
    duration_s: 3.0
    set: ["turbine.damper.enabled=true", "simulation.initial.q7_tower_fa_m=0.3"]
    steps:
      - at_s: 0
        expect: ["mean(damper_force_fa_N * nacelle_vel_fa_mps) > 0 over 1..3"]
  - name: wave_case_change       # the paper's H 4 m T 12 s sea, then H 8 m T 6 s from 1 s
    duration_s: 6.0
    steps:
      - at_s: 0
        expect: ["max(abs(wave_elev_m)) <= 2.001 m over 0..1"]
      - at_s: 1.0
        actions: [{case: [waves.height_m=8, waves.period_s=6]}]
        expect: ["abs(wave_elev_m) > 3.9 m within 6 s", "max(abs(wave_elev_m)) <= 4.001 m always"]
  - name: wind_case_change       # steady 11 m/s, then 18 m/s from 1 s (BEM rotor)
    duration_s: 1.5
    set: ["simulation.use_aero=true"]
    steps:
      - at_s: 0.05
        expect: ["abs(hub_wind_mps - 11) < 0.01 over 0..0.9"]
      - at_s: 1.0
        actions: [{case: [wind.hub_speed_mps=18]}]
        expect: ["abs(hub_wind_mps - 18) < 0.01 within 0.02 s", "Env_HubWind > 17.9 within 0.05 s"]
