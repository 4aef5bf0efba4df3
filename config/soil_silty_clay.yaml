# The paper's soil (section 3.1): silty clay, gamma' = 9.6 kN/m^3, c_u = 70 kPa, over the whole
# 45 m embedded length of the IEA-22 monopile. Matlock soft-clay curve (docs/design.md 1.3).
# eps50 = 0.007 for c_u 48-96 kPa (Peck, Hanson & Thornburn 1974, as tabulated by Reese & Van
# Impe 2001); J = 0.5 (Matlock 1970, Gulf of Mexico clays); epy_cu_ratio: initial p-y modulus
# E_py = 500 c_u (docs/model-soil-waves.md). damping_ratio is the paper's middle case 0.8 %.
damping_ratio: 0.008
elements_count: 12
layers:
  - kind: soft_clay
    top_m: 0.0
    bottom_m: 45.0
    gamma_eff_Npm3: 9600
    cu_Pa: 70000
    eps50_ratio: 0.007
    J_ratio: 0.5
    epy_cu_ratio: 500
    loading: static
