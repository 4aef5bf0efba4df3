# Free decay in lock-step (the sign convention end to end: owt-ctl's command -> DamperCmd ->
# force F on the damper mass, reaction -F on the nacelle): the SPI tower (0.8 % soil damping)
# with a 100 kN fore-aft hub force stepped on at 5 s and held, no wind, no waves, rotor
# stopped; damper off / passive (Den Hartog tuned 20 t) / active (ctl_hmd.yaml) / flipped (the
# active law with both gains negated: what a sign error anywhere on the path would do). The ring-down
# about the new static deflection gives the damping ratio (tests/ops/experiment.sh:
# regression of the log of the peaks, i.e. the log decrement).
experiment:
  title: "Free decay after a 100 kN hub force step: damper off / passive / active, lock-step"
  emulator_config: ../default.yaml
  controller_config: ctl_hmd.yaml
  bus_config: bus_lockstep50.yaml
  duration_s: 120
  quick_duration_s: 120
  settle_s: 5
  dt_s: 0.05
  # issue 15's full plant, started settled under the RNA's weight (start: static), so the
  # ring-down is the step's alone
  set: [simulation.initial.start=static, simulation.integrator_dt_s=0.01,
        simulation.use_aero=false, simulation.use_waves=false,
        simulation.hub_force.kind=step, simulation.hub_force.fa_N=1.0e5,
        simulation.hub_force.t_step_s=5, simulation.rotor_speed_rpm=0,
        soil.damping_ratio=0.008, simulation.soil_omega1_radps=0.83427]
  compare: damper
  baseline: off
  matrix:
    - dimension: damper
      options:
        - {name: off, ctl_mode: off, set: [turbine.damper.enabled=false]}
        - {name: passive, ctl_mode: off,
           set: [turbine.damper.enabled=true, turbine.damper.stiffness_Npm=13636,
                 turbine.damper.damping_Nspm=2026]}
        - {name: active, ctl_mode: active,
           set: [turbine.damper.enabled=true, turbine.damper.stiffness_Npm=13636,
                 turbine.damper.damping_Nspm=2026]}
        - {name: flipped, ctl_mode: active,
           set: [turbine.damper.enabled=true, turbine.damper.stiffness_Npm=13636,
                 turbine.damper.damping_Nspm=2026],
           ctl_set: [ctl.damper.disp_gain_Npm=-0.5e4, ctl.damper.gain_Nspm=0.5e4]}
