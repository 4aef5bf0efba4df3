# owt-hil top-level configuration: the IEA 22-MW monopile turbine on the paper's silty clay,
# the paper's regular wave (H 4 m, T 12 s), and a constant hub force standing in for the wind
# (set simulation.use_aero: true to run the BEM rotor of config/aero.yaml in config/wind.yaml).
turbine: !include turbine.yaml
soil: !include soil_silty_clay.yaml
waves: !include waves.yaml
aero: !include aero.yaml
wind: !include wind.yaml
simulation:
  dt_s: 0.01                 # plant step (bus period)
  duration_s: 600.0
  integrator: arkode-erk3    # arkode-erk3 (fixed, 3rd order; docs/model.md 6) | arkode-erk
                             # (fixed RK4) | rk4 | arkode-dopri (adaptive) | cvode-bdf
  integrator_dt_s: 0.01      # fixed-step size (a divisor of dt_s)
  rtol_ratio: 1.0e-6         # adaptive methods
  atol_m: 1.0e-8
  fixed_base: false          # true: q9..q12 = 0 (clamped at the base of the flexible member)
  rotor_speed_rpm: 7.061     # prescribed rotor speed (ROSCO rated; 25 m/s case 7.061 rpm)
  azimuth0_deg: 0.0
  rotor_speed_dof: false
  pitch_deg: 21.92           # OpenFAST 25 m/s operating point (docs/design.md 5)
  schedule_wind_mps: 0.0     # > 0: pitch and speed from the aero schedule (use_aero only)
  use_aero: false
  aero_coupling: per_step    # per_step: BEM once per integrator step, loads held (real time);
                             # per_stage: BEM in every RK stage (offline accuracy; docs/model.md 4)
  use_waves: true
  use_soil: true
  soil_omega1_radps: 0.0     # 0: first fore-aft frequency from a modal analysis at start-up
  initial:                   # initial conditions (docs/model.md 4a)
    start: rest              # rest | static: the equilibrium under the first step's loads
    q7_tower_fa_m: 0.0       # offsets from it: any coordinate by name with _m (q11, q12: _rad),
    q8_tower_ss_m: 0.0       # its rate with _mps (_radps); e.g. a free decay from q7 = 0.5 m
    q7_tower_fa_mps: 0.0
    q8_tower_ss_mps: 0.0
  hub_force:                 # the wind stand-in when use_aero is false
    kind: constant           # none | constant | step | sine
    fa_N: 1.067e6            # OpenFAST thrust at 25 m/s (docs/design.md 5)
    ss_N: 0.0
    amplitude_N: 0.0
    freq_Hz: 0.0
    t_step_s: 0.0
    ramp_s: 0.0
