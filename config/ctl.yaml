# Reference controller (owt-ctl) settings: the `ctl` mapping read by owt_ctl_params_from_cfg().
# Control laws and sign conventions: include/owt/ctl.h and docs/experiments.md.
ctl:
  dt_s: 0.05                 # control step; must equal the emulator's step in lock-step
  input_freeze_s: 0.0        # > 0: a nacelle acceleration unchanged this long is a frozen sensor:
                             # damper off, heartbeat Fault until it changes (0: no supervision)
  damper:
    mode: active             # off | passive | active (owt-ctl --mode overrides)
    gain_Nspm: 6.0e4         # velocity feedback: F on the damper mass = gain * v_nacelle
    passive_damp_Nspm: 0.0   # passive mode: actuator dashpot on the stroke velocity
    force_max_N: 1.5e5       # actuator force limit
    corner_Hz: 0.02          # velocity estimator band-pass corner (8x below 0.16 Hz)
    filter_damping_ratio: 0.7071
    stroke_soft_m: 1.2       # stroke protection starts here ... (turbine.yaml stroke 2 m)
    stroke_max_m: 1.8        # ... and allows no outward force beyond here
    center_stiff_Npm: 1.0e5  # centring force beyond stroke_soft_m
  pitch:
    law: hold                # hold | schedule | pi (pi needs the rotor-speed DOF); hold keeps
                             # the pitch found at start (the hub-force cases have no rotor)
    hold_deg: 0.0
    schedule_file: iea22/steady_state.csv
    wind_filter_s: 10.0      # low-pass of the hub wind before the schedule
    rated_speed_rpm: 7.06
    kp_s: 1.2
    ki_gain: 0.5
    theta_k_deg: 6.0
    pitch_min_deg: -4.01
    pitch_max_deg: 89.95
    rate_max_degps: 2.0
