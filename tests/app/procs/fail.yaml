# Built to fail: the same kinds against a broken controller configuration (damper off:
# DamperState_Mode stays 0) and a safe state demanded faster than the watchdog allows.
procedure:
  name: built_to_fail
  duration_s: 2.0
  ctl_set: ["ctl.damper.mode=off"]
  steps:
    - at_s: 0
      expect:
        - "DamperState_Mode == 1 within 0.2 s"
        - "max(abs(NacAccel_FA)) < 1 m/s^2 always"
    - at_s: 0.2
      expect:
        - "DamperState_Mode == 1 over 0.1..0.5"
    - at_s: 1.0
      actions: [stop_commands, stop_heartbeat]
      expect:
        - "watchdog == 1 within 0.3 s"
        - "watchdog == 0 always"
    - when: "t_s > 5"
      expect:
        - "watchdog == 1 within 0.1 s"
