# ROSCO's own tower damper against the nacelle hybrid mass damper (issue 16,
# docs/experiments.md): the IEA 22-MW turbine on the soil-pile model (SPI, 0.8 % soil
# damping) in 18 m/s IEC class A turbulence (seed 1) with the paper's regular wave, BEM rotor
# with the rotor-speed DOF in every case, lock-step over the bus at 50 ms (10 ms RK4 sub-steps):
#   rosco     ROSCO 2.10.1 with the IEA-22 DISCON.IN (pitch and torque, rotor-speed DOF), no
#             damper hardware (the baseline);
#   rosco_td  the same with TD_Mode = 1 (ROSCO's tower damper: pitch feedback of the nacelle
#             fore-aft acceleration, integrated and high-passed), written into the case
#             folder's DISCON.IN copy. The IEA-22 file has FA_KI = 0; the gain here is sized
#             for about 2 % of extra damping of the first fore-aft mode: c = 2 zeta m w =
#             2 * 0.02 * 1.5e6 kg * 0.86 rad/s = 5e4 N s/m over dT/dpitch ~ -1e7 N/rad at
#             18 m/s, FA_KI 0.005 rad s/m; HPF corner 0.1 rad/s (below the 0.86 rad/s mode),
#             saturation 5 deg;
#   owtctl_hmd owt-ctl: its own gain-scheduled PI pitch law on the rotor speed
#             (ctl.pitch.law=pi; generator torque: the plant's k w^2 law, capped at the
#             rated 31.2 MN.m) and the hybrid mass damper (ctl_hmd.yaml, the 20 t mass tuned
#             as in damper_matrix.yaml). One lock-step master per bus: ROSCO's pitch and
#             torque with owt-ctl's damper law beside it is not possible (docs/experiments.md).
# The ROSCO library and its DISCON.IN are not part of the repository: the environment
# variables OWT_ROSCO_LIB (the built libdiscon.so) and OWT_ROSCO_DISCON_IN name them
# (docs/controllers.md). LoggingLevel 0 in every ROSCO case: its debug files would be ~130 MB
# per 100 s.
experiment:
  title: "ROSCO tower damper vs hybrid mass damper: IEA 22-MW monopile, SPI, 18 m/s turbulence"
  emulator_config: ../default.yaml
  controller_config: ctl_hmd.yaml
  bus_config: bus_discon_hmd.yaml
  duration_s: 600
  quick_duration_s: 60
  settle_s: 30
  dt_s: 0.05
  set: [turbine.rna_rigid=false, waves.cm_coef=1.0, waves.cd_coef=0.6, waves.stretching=wheeler,
        aero.shaft_tilt_deg=0.0, aero.tower_shadow=false, aero.blade_deflection_geometry=false,
        simulation.integrator_dt_s=0.01, simulation.use_aero=true, wind.kind=turbulent,
        wind.duration_s=610, wind.dt_s=0.1, wind.turb_seed=1, wind.turb_class=A]
  compare: controller
  baseline: rosco
  # 18 m/s on SPI with 0.8 % soil damping: in every option (16 sets at most per list)
  matrix:
    - dimension: controller
      options:
        - {name: rosco, discon: $OWT_ROSCO_LIB, discon_infile: $OWT_ROSCO_DISCON_IN,
           discon_set: {LoggingLevel: 0},
           set: [turbine.damper.enabled=false, simulation.rotor_speed_dof=true,
                 wind.hub_speed_mps=18, simulation.schedule_wind_mps=18, soil.damping_ratio=0.008,
                 simulation.soil_omega1_radps=0.86582]}
        - {name: rosco_td, discon: $OWT_ROSCO_LIB, discon_infile: $OWT_ROSCO_DISCON_IN,
           discon_set: {LoggingLevel: 0, TD_Mode: 1, FA_KI: 0.005, FA_HPFCornerFreq: 0.1,
                        FA_IntSat: 0.087},
           set: [turbine.damper.enabled=false, simulation.rotor_speed_dof=true,
                 wind.hub_speed_mps=18, simulation.schedule_wind_mps=18, soil.damping_ratio=0.008,
                 simulation.soil_omega1_radps=0.86582]}
        # owt-ctl's law as tuned to this file's pinned point-mass plant (ctl_hmd.yaml now
        # holds issue 15's plant's: 0.1328 Hz, 1e4 / -1e4)
        - {name: owtctl_hmd, ctl_mode: active,
           set: [turbine.damper.enabled=true, turbine.damper.stiffness_Npm=14664,
                 turbine.damper.damping_Nspm=2178, simulation.rotor_speed_dof=true,
                 wind.hub_speed_mps=18, simulation.schedule_wind_mps=18, soil.damping_ratio=0.008,
                 simulation.soil_omega1_radps=0.86582],
           ctl_set: [ctl.pitch.law=pi, ctl.damper.band_Hz=0.1378,
                     ctl.damper.disp_gain_Npm=2.0e4, ctl.damper.gain_Nspm=-2.0e4]}
