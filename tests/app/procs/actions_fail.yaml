# Built to fail: the actions of actions.yaml against broken controllers (no input
# supervision, a slow one, the damper's sign flipped) and deadlines shorter than the
# watchdog (tests/app/procedure.py checks each deciding time and value).
procedures:
  - name: corrupt_commands_fast
    duration_s: 1.5
    steps:
      - at_s: 0.5
        actions: [corrupt_commands]
        expect: ["DamperState_Mode == safe within 0.3 s"]
  - name: freeze_no_supervision
    duration_s: 2.0
    ctl_set: ["ctl.input_freeze_s=0"]
    steps:
      - at_s: 0.5
        actions: [{fault: "freeze:nacelle_accel_fa_mps2"}]
        expect: ["CtlHeartbeat_State == Fault within 0.25 s"]
  - name: freeze_slow_supervision
    duration_s: 3.0
    ctl_set: ["ctl.input_freeze_s=1.5"]
    steps:
      - when: "t_s >= 0.5"
        actions: [{fault: "freeze:nacelle_accel_fa_mps2"}]
        expect: ["DamperState_Mode == safe within 0.3 s", "watchdog == 0 always"]
  - name: override_held
    duration_s: 1.0
    steps:
      - at_s: 0.5
        actions: [{override: "nacelle_accel_fa_mps2=0.3"}]
        expect: ["NacAccel_FA != 0.3 within 0.1 s"]
  - name: sign_flipped
    duration_s: 3.0
    set: ["turbine.damper.enabled=true", "simulation.initial.q7_tower_fa_m=0.3"]
    ctl_set: ["ctl.damper.gain_Nspm=-6e4"]
    steps:
      - at_s: 0
        expect: ["mean(damper_force_fa_N * nacelle_vel_fa_mps) > 0 over 1..3"]
  - name: pitch_rate_too_fast
    duration_s: 3.0
    set: ["simulation.use_aero=true"]
    ctl_set: ["ctl.pitch.law=schedule", "ctl.pitch.rate_max_degps=4"]
    steps:
      - at_s: 0.05
        expect: ["abs(rate(PitchCmd_B1, 1 s)) <= 2.01 deg/s always"]
  - name: stroke_unprotected
    duration_s: 13.0
    controller_config: ../../../config/experiments/ctl_hmd.yaml
    set: ["simulation.initial.start=static", "turbine.damper.enabled=true",
          "turbine.damper.stiffness_Npm=13636", "turbine.damper.damping_Nspm=2026",
          "waves.height_m=18", "waves.period_s=14"]
    ctl_set: ["ctl.damper.stroke_soft_m=50", "ctl.damper.stroke_max_m=60",
              "ctl.damper.gain_stroke_zero_m=0"]
    steps:
      - at_s: 0
        expect: ["max(abs(damper_stroke_fa_m)) < 2 m always"]
  - name: at_end_fails
    duration_s: 1.0
    steps:
      - at_s: 0
        expect: ["rms(nacelle_accel_fa_mps2) > 1 m/s^2 at end of 0.2..0.8"]
  - name: wave_case_too_small    # H 8 m from 1 s: the crest is 4 m, never 4.5 m
    duration_s: 5.5
    steps:
      - at_s: 1.0
        actions: [{case: [waves.height_m=8, waves.period_s=6]}]
        expect: ["abs(wave_elev_m) > 4.5 m within 4 s"]
  - name: wind_case_too_slow     # 18 m/s from 1 s: never above 20 m/s
    duration_s: 1.5
    set: ["simulation.use_aero=true"]
    steps:
      - at_s: 1.0
        actions: [{case: [wind.hub_speed_mps=18]}]
        expect: ["Env_HubWind > 20 within 0.1 s"]
  - name: grid_loss_torque_kept  # a grid loss takes the torque: it cannot stay above 1 MN*m
    duration_s: 1.0
    set: ["simulation.use_aero=true"]
    steps:
      - at_s: 0.5
        actions: [grid_loss]
        expect: ["Rotor_GenTorque > 1 MN*m over 0..0.2"]
      - at_s: 0.8
        actions: [grid_restore]
        expect: ["Rotor_GenTorque == 0 within 0.1 s"]
