# Watchdog and safe state on command loss (docs/testing-firmware.md): the controller stops
# sending commands and heartbeats at 1 s; the emulator must enter its safe state within
# the watchdog timeout (config/bus.yaml watchdog_timeout_s 0.5 s) plus a step, report it on
# the bus (DamperState_Mode 3, EmuStatus_Mode 4), put the damper force to 0 and stay there.
procedure:
  name: watchdog_command_loss
  duration_s: 3.0
  steps:
    - at_s: 0
      expect:
        - "watchdog == 0 over 0.2..1.0"
        - "abs(rate(pitch1_rad)) <= 2 deg/s always"
    - at_s: 1.0
      actions: [stop_commands, stop_heartbeat]
      expect:
        - "watchdog == 1 within 0.52 s"
        - "watchdog == 0 over 0..0.35"
        - "DamperState_Mode == 3 within 0.6 s"
        - "EmuStatus_Mode == 4 within 0.6 s"
        - "abs(damper_force_fa_N) == 0 over 0.6..2.0"
