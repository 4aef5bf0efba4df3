# The demo (tools/demo): the emulator and the reference controller on vcan0, lock-step at
# 50 ms, the IEA 22-MW monopile on the paper's silty clay (soil damping 0.8 %) with the
# paper's regular wave (H 4 m, T 12 s) and 30 m/s IEC class A turbulence (seed 1, the same
# field in every case) on the parked rotor (rotor stopped, blades feathered at 90 deg): the lightly
# aero-damped case where a tower damper matters (IEC DLC 6.x; docs/experiments.md). Damper off,
# passive (the turbine's 20 t tuned mass damper at Den Hartog's optimum for the 0.1328 Hz
# mode of issue 15's plant) and active (the same mass driven by owt-ctl: a hybrid mass damper). 3 x 6000 steps.
experiment:
  title: "Demo: hybrid tower damper, IEA 22-MW monopile, parked in 30 m/s turbulence, lock-step over vcan0"
  emulator_config: ../default.yaml
  controller_config: ctl_hmd.yaml
  bus_config: bus_lockstep50.yaml
  duration_s: 300
  quick_duration_s: 120
  settle_s: 30               # skip the start-up transient
  dt_s: 0.05
  set: [simulation.integrator_dt_s=0.01, simulation.use_aero=true, wind.kind=turbulent,
        wind.duration_s=310, wind.dt_s=0.1, wind.turb_seed=1, wind.hub_speed_mps=30,
        simulation.rotor_speed_rpm=0, simulation.pitch_deg=90, soil.damping_ratio=0.008,
        simulation.initial.start=static,
        simulation.soil_omega1_radps=0.83427]
  compare: damper
  baseline: off
  matrix:
    - dimension: damper
      options:
        - {name: off, ctl_mode: off, set: [turbine.damper.enabled=false]}
        # Den Hartog for mu = 0.0103 (20 t on the 1.93e6 kg modal mass of the SPI mode):
        # f_d = 0.132777 / (1 + mu) = 0.1314 Hz (k = 13636 N/m), zeta_d = 6.13 % (c = 2026 N s/m)
        - {name: passive, ctl_mode: off,
           set: [turbine.damper.enabled=true, turbine.damper.stiffness_Npm=13636,
                 turbine.damper.damping_Nspm=2026]}
        - {name: active, ctl_mode: active,
           set: [turbine.damper.enabled=true, turbine.damper.stiffness_Npm=13636,
                 turbine.damper.damping_Nspm=2026]}
