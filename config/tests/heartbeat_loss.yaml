# Watchdog and safe state on heartbeat loss (docs/testing-firmware.md): the controller keeps
# sending commands but its heartbeat (CtlHeartbeat) stops at 1 s; the emulator supervises the
# heartbeat once it has seen one and must enter its safe state within the watchdog timeout
# (config/bus.yaml watchdog_timeout_s 0.5 s) after the last heartbeat, report it on the bus
# and take the damper force to 0. The heartbeat is withheld on the way (as a gateway between
# controller and emulator would: the controller's alive counter runs on), so when it comes
# back at 2 s its first frame jumps the counter by more than 3 and the emulator rejects it
# (E2E, EmuRxStat_BadCounter); the next one, a heartbeat cycle (0.1 s) later, is accepted and
# the next command clears the safe state.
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
        - "EmuRxStat_BadCounter > 0 within 0.15 s"
        - "watchdog == 0 within 0.2 s"
        - "DamperState_Mode == Force within 0.25 s"
