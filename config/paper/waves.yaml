# The paper's sea state (section 3.2, docs/design.md 1.3): a regular linear wave, H = 4 m, T = 12 s,
# in 34 m of water; Morison C_M 1.0, C_D 0.6, rho 1025 kg/m^3, integrated to the
# instantaneous surface (Wheeler). The turbine's own coefficients: config/waves.yaml.
# kind: none | regular | jonswap. The jonswap fields are used only with kind: jonswap
# (they are read either way so a --set can switch the kind).
kind: regular
stretching: wheeler        # wheeler | constant (kinematics above MSL)
depth_m: 34.0
g_mps2: 9.80665
rho_kgpm3: 1025.0
cm_coef: 1.0
cd_coef: 0.6
x_m: 0.0
height_m: 4.0
period_s: 12.0
# irregular sea (beyond the paper)
hs_m: 4.0
tp_s: 12.0
gamma_ratio: 3.3
f_min_Hz: 0.02
f_max_Hz: 0.5
components_count: 200
phase_seed: 1
gauss_count: 24
