# Reference controller settings of the turbulent-wind damper experiments (demo.yaml,
# damper_matrix.yaml): a hybrid mass damper (docs/experiments.md). The hardware is the
# turbine's 20 t tuned mass damper, retuned by the experiment to Den Hartog's optimum for the
# configuration's first fore-aft mode; owt-ctl adds a force band-limited around that mode.
# The values here are for the soil-pile case (issue 15's plant, parked: 0.1328 Hz); the
# fixed-base options of the matrix override band_Hz and disp_gain_Npm with owt-ctl --set
# (ctl_set).
ctl:
  dt_s: 0.05
  damper:
    mode: active
    band_Hz: 0.1328            # band-pass centre: the first fore-aft mode (owt-hil modal)
    band_damping_ratio: 0.5    # half-power band 0.069..0.207 Hz
    disp_gain_Npm: 0.5e4       # F on the mass = disp_gain * x_bp + gain * v_bp: in phase with
    gain_Nspm: -0.5e4          # the nacelle displacement, 40 deg late at the mode (see docs;
                               # 1e4 used 1.38 m of stroke for nothing in the 300 s demo)
    cancel_stiff_Npm: 0.0
    cancel_damp_Nspm: 0.0
    force_max_N: 3.0e4         # about 10 x the largest force the law asks in the demo
    corner_Hz: 0.02            # estimator corner (leaky integrators)
    filter_damping_ratio: 0.7071
    gain_stroke_start_m: 1.2   # stroke-aware gain: the feedback backs off when the |stroke|
    gain_stroke_zero_m: 1.6    # envelope passes 1.2 m, none at 1.6 m (operating rotor: the
    stroke_env_s: 30.0         # passive absorber alone reaches 1.8 m there)
    stroke_soft_m: 1.4         # stroke protection (turbine.yaml end-stops at 2 m)
    stroke_max_m: 1.8
    center_stiff_Npm: 1.0e5
  pitch:
    law: hold                  # parked/feathered: keep the pitch the turbine has
    schedule_file: ../iea22/steady_state.csv
    wind_filter_s: 10.0
    pitch_min_deg: -4.01
    pitch_max_deg: 89.95
    rate_max_degps: 2.0
