# Built to pass: every expectation kind, triggers at a time and on a condition, the
# command stream and heartbeat withheld, a sensor freeze fault (tests/app/procedure.py).
procedure:
  name: built_to_pass
  duration_s: 2.0
  steps:
    - at_s: 0
      expect:
        - "watchdog == 0 over 0.1..0.8"
        - "DamperState_Mode == 1 within 0.2 s"
        - "max(abs(NacAccel_FA)) < 1 m/s^2 always"
    - at_s: 0.3
      actions:
        - fault: "freeze:nacelle_accel_fa_mps2"
      expect:
        - "std(NacAccel_FA, 0.1 s) == 0 over 0.15..0.5"
    - at_s: 1.0
      actions: [stop_commands, stop_heartbeat]
      expect:
        - "watchdog == 1 within 0.52 s"
    - when: "watchdog == 1"
      expect:
        - "DamperState_Mode == 3 within 0.05 s"
        - "damper_force_fa_N == 0 over 0.1..0.5"
