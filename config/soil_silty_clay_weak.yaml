# The paper's weaker soil (section 3.4, Fig. 8b): silty clay, gamma' = 9.3 kN/m^3, c_u = 60 kPa.
# Same curve choices as soil_silty_clay.yaml (eps50 0.007 for c_u 48-96 kPa, J 0.5,
# E_py = 500 c_u, docs/model-soil-waves.md).
damping_ratio: 0.008
elements_count: 12
layers:
  - kind: soft_clay
    top_m: 0.0
    bottom_m: 45.0
    gamma_eff_Npm3: 9300
    cu_Pa: 60000
    eps50_ratio: 0.007
    J_ratio: 0.5
    epy_cu_ratio: 500
    loading: static
