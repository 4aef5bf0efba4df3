# wind.yaml: inflow (owt/wind.h, docs/model-aero.md).
# kind: steady | hub | turbulent | bts
#   steady:    hub_speed_mps (+ shear_exp)
#   hub:       hub_file: CSV with columns t_s, u_mps (hub-height series, shear applied)
#   turbulent: IEC 61400-1 NTM, Kaimal + exponential coherence, Veers' method (below)
#   bts:       bts_file: a TurbSim full-field file
kind: steady
hub_speed_mps: 11.0
hub_height_m: 170.0
shear_exp: 0.14          # power law, offshore
turb_class: A            # I_ref 0.16 (B 0.14, C 0.12)
turb_seed: 1
duration_s: 600.0
dt_s: 0.1
grid_points_count: 15    # 15 x 15 points
grid_width_m: 300.0
grid_height_m: 300.0
lambda1_m: 42.0          # IEC turbulence scale parameter at 170 m (0.7 * 60 m)
