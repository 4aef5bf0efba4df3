# Watchdog and safe state on heartbeat loss (docs/testing-firmware.md): the controller keeps
# sending commands but its heartbeat (CtlHeartbeat) stops at 1 s; the emulator supervises the
# heartbeat once it has seen one and must enter its safe state within the watchdog timeout
# (config/bus.yaml watchdog_timeout_s 0.5 s) after the last heartbeat, report it on the bus
# and take the damper force to 0; when the heartbeat comes back the next command clears it.
procedure:
  name: heartbeat_loss
  duration_s: 3.0
  steps:
    - at_s: 0
      expect:
        - "watchdog == 0 over 0.2..1.0"
        - "CtlHeartbeat_State == Running within 0.1 s"
    - at_s: 1.0
      actions: [stop_heartbeat]
      expect:
        - "watchdog == 1 within 0.52 s"
        - "DamperState_Mode == SafeState within 0.6 s"
        - "abs(damper_force_fa_N) == 0 over 0.6..1.0"
    - at_s: 2.0
      actions: [resume_heartbeat]
      expect:
        - "watchdog == 0 within 0.1 s"
        - "DamperState_Mode == Force within 0.15 s"
