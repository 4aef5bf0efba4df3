# The demo (tools/demo): the emulator and the reference controller on vcan0, lock-step,
# the IEA 22-MW monopile on silty clay (config/default.yaml) under the paper's regular wave
# and a 20 kN fore-aft hub force oscillating at the first tower frequency (0.14 Hz with SPI):
# a forced-resonance test, the case a tower damper is for. Damper off versus an active mass
# damper driven by owt-ctl. Short enough for the User-Mode Linux guest (~100 lock-step steps
# per second there): 2 x 6000 steps.
experiment:
  title: "Demo: active tower damper, IEA 22-MW monopile, lock-step over vcan0"
  emulator_config: ../default.yaml
  controller_config: ../ctl.yaml
  bus_config: bus_lockstep.yaml
  duration_s: 120
  quick_duration_s: 40
  settle_s: 20               # skip the start-up transient of the thrust step
  dt_s: 0.02
  set: [simulation.hub_force.kind=sine, simulation.hub_force.fa_N=0,
        simulation.hub_force.amplitude_N=20000, simulation.hub_force.freq_Hz=0.14]
  compare: damper
  baseline: off
  matrix:
    - dimension: damper
      options:
        - {name: off, ctl_mode: off, set: [turbine.damper.enabled=false]}
        # an active mass damper: a 50 t reaction mass on a soft spring (0.05 Hz, well below the
        # 0.14 Hz tower mode, so the actuator force, not the spring, moves it); see
        # docs/experiments.md for why the turbine's tuned mass damper is not driven here
        - {name: active, ctl_mode: active,
           set: [turbine.damper.enabled=true, turbine.damper.mass_kg=50000,
                 turbine.damper.stiffness_Npm=5000, turbine.damper.damping_Nspm=5000]}
