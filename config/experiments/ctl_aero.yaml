# Reference controller settings of the aero cases (config/experiments/damper_matrix.yaml):
# config/ctl.yaml with the pitch following the IEA-22 schedule of the filtered hub wind.
ctl:
  dt_s: 0.02
  damper:
    mode: active
    gain_Nspm: 6.0e4
    passive_damp_Nspm: 0.0
    force_max_N: 1.5e5
    corner_Hz: 0.02
    filter_damping_ratio: 0.7071
    stroke_soft_m: 1.2
    stroke_max_m: 1.8
    center_stiff_Npm: 1.0e5
  pitch:
    law: schedule
    schedule_file: ../iea22/steady_state.csv
    wind_filter_s: 10.0
    pitch_min_deg: -4.01
    pitch_max_deg: 89.95
    rate_max_degps: 2.0
