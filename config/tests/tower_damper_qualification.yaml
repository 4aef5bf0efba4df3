# The qualification suite of a tower-damper controller (docs/testing-firmware.md): the
# procedures a firmware team runs against its controller, against owt-ctl in process or
# over a bus (--bus IFACE). Each file holds one or more procedures; `owt-hil test` on this file
# runs them all, one JUnit <testsuite> per procedure, exit 0 only when every one passed.
suite:
  name: tower_damper_qualification
  procedures:
    - watchdog_command_loss.yaml    # commands and heartbeat stop: safe state within the timeout
    - heartbeat_loss.yaml           # the heartbeat alone stops, then comes back
    - corrupted_frames.yaml         # commands with a wrong CRC; corrupted sensor frames
    - sensor_freeze_recovery.yaml   # a frozen accelerometer: controller Fault, then recovery
    - stroke_50yr_wave.yaml         # damper stroke inside its end stops in the 50-year wave
    - rms_reduction.yaml            # the claimed nacelle-acceleration RMS reduction
    - pitch_limits.yaml             # pitch rate and pitch limits
