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
