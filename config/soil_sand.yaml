# Medium-dense submerged sand (beyond the paper; section 3.4 mentions sand curves): API RP 2GEO
# tanh curve. phi' = 35 deg, gamma' = 10 kN/m^3; k = 16.3 MN/m^3 (60 lb/in^3, medium dense
# below the water table: Reese, Cox & Koop 1974, as tabulated by Reese & Van Impe 2001).
damping_ratio: 0.008
elements_count: 12
layers:
  - kind: sand
    top_m: 0.0
    bottom_m: 45.0
    gamma_eff_Npm3: 10000
    friction_angle_deg: 35
    k_Npm3: 16.3e6
    loading: static
