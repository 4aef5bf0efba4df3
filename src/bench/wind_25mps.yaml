# Inflow of the benchmark case: IEC 61400-1 NTM class A at 25 m/s hub speed (Kaimal,
# exponential coherence, Veers), 15 x 15 points over 300 m x 300 m, 0.1 s, 120 s record
# (periodic in time, so longer runs wrap; the per-step cost does not depend on the length,
# and a short record keeps the start-up cheap under callgrind).
kind: turbulent
hub_speed_mps: 25.0
hub_height_m: 170.0
shear_exp: 0.14
turb_class: A
turb_seed: 1
duration_s: 120.0
dt_s: 0.1
grid_points_count: 15
grid_width_m: 300.0
grid_height_m: 300.0
lambda1_m: 42.0
