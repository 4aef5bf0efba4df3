# owt-hil test --controller discon:LIB,INFILE with the test controller library
# (tests/ctl/discon_test_lib.c: PI pitch on generator speed, k w^2 torque): the BEM rotor with
# its speed DOF in a steady 15 m/s wind. The library commands the generator torque, so a grid
# loss (no torque) speeds the rotor up and grid_restore gives back the last torque command.
# With INFILE "mode fail, fail_at_s 1" the library stops at 1 s (aviFAIL < 0): discon_failure
# passes (heartbeat Fault, the emulator's safe state); with the normal INFILE it fails.
procedures:
  - name: discon_grid_loss
    duration_s: 4.0
    set: [simulation.use_aero=true, simulation.rotor_speed_dof=true, wind.kind=steady,
          wind.hub_speed_mps=15, simulation.schedule_wind_mps=15]
    steps:
      - at_s: 0.05
        expect: ["CtlHeartbeat_State == Running within 0.1 s",
                 "GenTorqueCmd_Torque > 20 MN*m within 0.1 s",
                 "abs(Rotor_Speed - 0.7394) < 0.03 over 0..1.5"]
      - at_s: 1.5
        actions: [grid_loss]
        expect: ["Rotor_GenTorque == 0 within 0.02 s", "Rotor_Speed > 0.75 within 1 s"]
      - at_s: 3.0
        actions: [grid_restore]
        expect: ["Rotor_GenTorque > 20 MN*m within 0.02 s", "watchdog == 0 always"]
  - name: discon_failure
    duration_s: 2.0
    set: [simulation.use_aero=true, simulation.rotor_speed_dof=true, wind.kind=steady,
          wind.hub_speed_mps=15, simulation.schedule_wind_mps=15]
    steps:
      - at_s: 0.5
        expect: ["CtlHeartbeat_State == Fault within 0.6 s", "watchdog == 1 within 1.2 s"]
