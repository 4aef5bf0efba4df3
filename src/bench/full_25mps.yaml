# The benchmark case: the paper's 25 m/s case with everything on (docs/design.md 1.1-1.3):
# 12 DOF on the paper's silty clay (Matlock p-y, 0.8 % soil damping), BEM on three flexible
# blades in an IEC class A turbulent field (Veers, 15 x 15 points) at 25 m/s, the paper's
# regular wave through Morison, pitch and speed from the aero schedule at 25 m/s.
# The nacelle mass damper is switched on by tools/bench (--set turbine.damper.enabled=true),
# since turbine.yaml is included whole. tools/bench also switches fixed base, the integrator
# and the step through the simulator's options.
turbine: !include ../../config/turbine.yaml
soil: !include ../../config/soil_silty_clay.yaml
waves: !include ../../config/waves.yaml
aero: !include ../../config/aero.yaml
wind: !include wind_25mps.yaml
simulation:
  dt_s: 0.01
  duration_s: 600.0
  integrator: arkode-erk3    # fixed-step, Kutta's 3rd order (the default, docs/model.md 6)
  integrator_dt_s: 0.0        # 0: one integrator step per plant step (dt_s)
  rtol_ratio: 1.0e-6         # arkode-dopri runs
  atol_m: 1.0e-8
  fixed_base: false
  rotor_speed_rpm: 7.061
  azimuth0_deg: 0.0
  rotor_speed_dof: false
  pitch_deg: 21.92
  schedule_wind_mps: 25.0    # pitch and rotor speed from the schedule at 25 m/s
  use_aero: true
  aero_coupling: per_step    # BEM once per integrator step, loads held over its stages (real time)
  use_waves: true
  use_soil: true
  soil_omega1_radps: 0.0
  hub_force:
    kind: none
    fa_N: 0.0
    ss_N: 0.0
    amplitude_N: 0.0
    freq_Hz: 0.0
    t_step_s: 0.0
    ramp_s: 0.0
