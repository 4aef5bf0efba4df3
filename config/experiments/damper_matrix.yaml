# The damper experiment matrix of DESIGN 2 (users' case 3): damper off / passive (the
# turbine's tuned mass damper, 20 t at 0.16 Hz) / active (owt-ctl driving a 50 t reaction mass,
# docs/experiments.md), fixed base versus soil-pile interaction with the paper's soil damping
# 0 / 0.8 / 8 %, two mean wind speeds of an IEC class A turbulent field (the same seed in
# every case) on the BEM rotor, the paper's regular wave. Full run: 24 cases x 300 s;
# --quick: the three damper options at SPI 0.8 %, 11 m/s, 60 s.
experiment:
  title: "Tower damper matrix: IEA 22-MW monopile, turbulent wind, lock-step over the bus"
  emulator_config: ../default.yaml
  controller_config: ctl_aero.yaml
  bus_config: bus_lockstep.yaml
  duration_s: 300
  quick_duration_s: 60
  settle_s: 30
  dt_s: 0.02
  set: [simulation.use_aero=true, wind.kind=turbulent, wind.duration_s=310, wind.dt_s=0.1]
  compare: damper
  baseline: off
  matrix:
    - dimension: damper
      options:
        - {name: off, ctl_mode: off, set: [turbine.damper.enabled=false]}
        - {name: passive, ctl_mode: off, set: [turbine.damper.enabled=true]}
        - {name: active, ctl_mode: active,
           set: [turbine.damper.enabled=true, turbine.damper.mass_kg=50000,
                 turbine.damper.stiffness_Npm=5000, turbine.damper.damping_Nspm=5000]}
    - dimension: foundation
      options:
        - {name: fixed, quick: false, set: [simulation.fixed_base=true]}
        - {name: spi0, quick: false, set: [soil.damping_ratio=0.0]}
        - {name: spi0.8, set: [soil.damping_ratio=0.008]}
        - {name: spi8, quick: false, set: [soil.damping_ratio=0.08]}
    - dimension: wind
      options:
        - {name: 11mps, set: [wind.hub_speed_mps=11, simulation.schedule_wind_mps=11]}
        - {name: 18mps, quick: false, set: [wind.hub_speed_mps=18, simulation.schedule_wind_mps=18]}
