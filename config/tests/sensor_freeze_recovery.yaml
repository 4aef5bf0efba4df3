# Recovery after a sensor freeze (docs/testing-firmware.md): the nacelle fore-aft
# accelerometer freezes at 1 s for 1 s. The controller must notice within 0.3 s (owt-ctl:
# ctl.input_freeze_s 0.2 s), say Fault in its heartbeat, which puts the emulator in its safe
# state at once; when the sensor moves again it must say Running and damp again, and the
# emulator leave its safe state, within 0.1 s.
procedure:
  name: sensor_freeze_recovery
  duration_s: 4.0
  ctl_set: ["ctl.input_freeze_s=0.2"]
  steps:
    - at_s: 0
      expect:
        - "watchdog == 0 over 0..1.0"
    - at_s: 1.0
      actions: [{fault: "freeze:nacelle_accel_fa_mps2"}]
      expect:
        - "std(NacAccel_FA, 0.1 s) == 0 over 0.15..1.0"
        - "CtlHeartbeat_State == Fault within 0.3 s"
        - "DamperState_Mode == SafeState within 0.35 s"
    - at_s: 2.0
      actions: [{clear_fault: "freeze:nacelle_accel_fa_mps2"}]
      expect:
        - "CtlHeartbeat_State == Running within 0.1 s"
        - "DamperState_Mode == Force within 0.1 s"
        - "watchdog == 0 over 0.1..2.0"
