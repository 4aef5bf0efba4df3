# The full model's column of the paper reproduction (tools/reproduce-paper --model full,
# docs/paper-reproduction.md): the same cases as paper.yaml, with the turbine's full model
# (config/turbine.yaml, waves.yaml, aero.yaml) in place of the paper's model choices.
# The paper's load cases (Xue et al., "Why pile-soil interaction matters", sections 3.2-3.4): the IEA 22-MW
# monopile turbine on the paper's silty clay (gamma' 9.6 kN/m^3, c_u 70 kPa), the regular Airy
# wave H = 4 m, T = 12 s (config/paper/waves.yaml), the BEM rotor (config/aero.yaml) in IEC class A
# turbulence. The rotor turns at the steady-state schedule's speed and the blades hold the
# schedule's pitch for the mean wind (simulation.schedule_wind_mps), as the paper's constant
# rotor speed; no pitch controller. Per case (config/paper/cases.csv): wind speed by --set,
# fixed base / soil damping by --fixed-base / --soil-damping. docs/paper-reproduction.md.
turbine: !include ../turbine.yaml # the full model: the RNA as a rigid body (issue 15)
soil: !include ../soil_silty_clay.yaml
waves: !include ../waves.yaml   # HydroDyn C_M 2.0, C_D 1.0, loads to the mean surface
aero: !include ../aero.yaml     # tilt 6 deg, tower shadow, deflected blades
wind:
  kind: turbulent          # IEC 61400-1 NTM, Kaimal + exponential coherence, Veers
  hub_speed_mps: 25.0      # set per case
  hub_height_m: 170.0
  shear_exp: 0.14
  turb_class: A            # the paper: IEC class A (I_ref 0.16)
  turb_seed: 1             # the same seed for every case
  duration_s: 600.0        # the paper's records; the field is periodic in time
  dt_s: 0.1
  grid_points_count: 15
  grid_width_m: 300.0
  grid_height_m: 300.0
  lambda1_m: 42.0
simulation:
  dt_s: 0.05               # output step (20 Hz: 40 samples per period of the 0.5 Hz plot limit)
  duration_s: 600.0
  integrator: arkode-erk   # fixed-step RK4 (the paper used ode45: adaptive; see the doc)
  integrator_dt_s: 0.01
  rtol_ratio: 1.0e-6
  atol_m: 1.0e-8
  fixed_base: false
  rotor_speed_rpm: 7.061   # replaced by the schedule (schedule_wind_mps > 0)
  azimuth0_deg: 0.0
  rotor_speed_dof: false
  pitch_deg: 21.92         # replaced by the schedule
  schedule_wind_mps: 25.0  # set per case
  use_aero: true
  use_waves: true
  use_soil: true
  soil_omega1_radps: 0.0   # first fore-aft frequency from the modal analysis (soil dashpots)
  hub_force:
    kind: none
