# Safe state on corrupted frames (docs/testing-firmware.md): from 1 s every command frame
# of the controller carries a wrong CRC; the emulator rejects each (counted on the bus in
# EmuRxStat_BadCrc) and, with no valid command for the watchdog timeout, enters its safe
# state. Sensor frames corrupted on the way to the controller (the emulator's corrupt
# fault on NacAccel) must not trip anything: the lock-step master asks again.
procedure:
  name: corrupted_frames
  duration_s: 3.0
  steps:
    - at_s: 0.2
      actions: [{fault: "corrupt:NacAccel,every=3"}]
      expect:
        - "watchdog == 0 over 0..0.8"
    - at_s: 1.0
      actions: [corrupt_commands]
      expect:
        - "EmuRxStat_BadCrc > 0 within 0.2 s"
        - "watchdog == 1 within 0.52 s"
        - "DamperState_Mode == SafeState within 0.6 s"
    - at_s: 2.0
      actions: [clear_corruption]
      expect:
        - "DamperState_Mode == Force within 0.05 s"
        - "watchdog == 0 over 0.05..1.0"
