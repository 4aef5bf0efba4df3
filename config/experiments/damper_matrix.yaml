# The damper experiment matrix of docs/design.md 2 (users' case 3): damper off / passive (the
# turbine's 20 t tuned mass damper, retuned per foundation to Den Hartog's optimum) / active
# (the same mass driven by owt-ctl, ctl_hmd.yaml: a hybrid mass damper, docs/experiments.md),
# x fixed base / soil-pile interaction with the paper's soil damping 0 / 0.8 / 8 %, x two wind
# cases of an IEC class A turbulent field (seed 1 in every case) on the BEM rotor with the
# paper's regular wave: parked at 30 m/s (rotor stopped, blades feathered at 90 deg; lightly aero-damped)
# and operating at 11 m/s (schedule pitch; aero-damped). Full run: 24 cases x 300 s at 50 ms;
# --quick: the three damper options, SPI 0.8 %, parked, 120 s (the ctest vcan check).
experiment:
  title: "Tower damper matrix: IEA 22-MW monopile, turbulent wind, lock-step over the bus"
  emulator_config: ../default.yaml
  controller_config: ctl_hmd.yaml
  bus_config: bus_lockstep50.yaml
  duration_s: 300
  quick_duration_s: 120
  settle_s: 30
  dt_s: 0.05
  # issue 15's full plant (rigid RNA, C_M 2.0, tilt, shadow, deflected blades), started
  # settled (start: static: from rest the overhanging RNA's weight rings the tower by 0.6 m)
  set: [simulation.initial.start=static,
        simulation.integrator_dt_s=0.01, simulation.use_aero=true, wind.kind=turbulent,
        wind.duration_s=310, wind.dt_s=0.1, wind.turb_seed=1]
  compare: damper
  baseline: off
  matrix:
    - dimension: damper
      options:
        - {name: off, ctl_mode: off, set: [turbine.damper.enabled=false]}
        - {name: passive, ctl_mode: off, set: [turbine.damper.enabled=true]}
        - {name: active, ctl_mode: active, set: [turbine.damper.enabled=true]}
    # Den Hartog tuning of the 20 t mass per foundation from `owt-hil modal` (mu from the
    # split of the two modes of an exactly tuned undamped absorber, docs/experiments.md;
    # issue 15's plant, parked):
    #   fixed: f1 0.155809 Hz, mu 0.0108 -> f_d 0.1541 Hz, k 18762 N/m, zeta_d 6.25 %, c 2423 N s/m
    #   SPI:   f1 0.132777 Hz, mu 0.0103 -> f_d 0.1314 Hz, k 13636 N/m, zeta_d 6.13 %, c 2026 N s/m
    # and the active law's displacement gain with the same ratio to k (0.367)
    # (the SPI soil dashpots get omega1 explicitly: the start-up modal analysis cannot name
    # the tower mode once a tuned absorber splits it)
    - dimension: foundation
      options:
        - {name: fixed, quick: false,
           set: [simulation.fixed_base=true, turbine.damper.stiffness_Npm=18762,
                 turbine.damper.damping_Nspm=2423],
           ctl_set: [ctl.damper.band_Hz=0.1558, ctl.damper.disp_gain_Npm=6.88e3,
                     ctl.damper.gain_Nspm=-6.88e3]}
        - {name: spi0, quick: false,
           set: [soil.damping_ratio=0.0, simulation.soil_omega1_radps=0.83427,
                 turbine.damper.stiffness_Npm=13636, turbine.damper.damping_Nspm=2026]}
        - {name: spi0.8,
           set: [soil.damping_ratio=0.008, simulation.soil_omega1_radps=0.83427,
                 turbine.damper.stiffness_Npm=13636, turbine.damper.damping_Nspm=2026]}
        - {name: spi8, quick: false,
           set: [soil.damping_ratio=0.08, simulation.soil_omega1_radps=0.83427,
                 turbine.damper.stiffness_Npm=13636, turbine.damper.damping_Nspm=2026]}
    - dimension: wind
      options:
        - {name: parked30, set: [wind.hub_speed_mps=30, simulation.rotor_speed_rpm=0,
                                 simulation.pitch_deg=90, simulation.schedule_wind_mps=0]}
        - {name: op11, quick: false,
           set: [wind.hub_speed_mps=11, simulation.schedule_wind_mps=11],
           ctl_set: [ctl.pitch.law=schedule]}
