# Sea state (docs/design.md 1.3, docs/model-soil-waves.md): the paper's regular linear wave (section
# 3.2), H = 4 m, T = 12 s, in 34 m of water, with the IEA 22-MW monopile's own HydroDyn
# coefficients: C_D = SimplCd = 1.0, C_M = 1 + SimplCa = 2.0 (turbine.csv morison_Cd,
# morison_Ca; DNV-RP-C205 6.7: C_A = 1 for a circular cylinder, C_D 0.65 smooth to 1.05
# rough), loads to the mean surface (linear HydroDyn practice, no stretching). The paper's C_M 1.0 / C_D 0.6 with Wheeler
# stretching: config/paper/waves.yaml.
# kind: none | regular | jonswap. The jonswap fields are used only with kind: jonswap
# (they are read either way so a --set can switch the kind).
kind: regular
stretching: mean           # wheeler | constant (kinematics to eta(t)) | mean (loads to MSL only)
depth_m: 34.0
g_mps2: 9.80665
rho_kgpm3: 1025.0
cm_coef: 2.0              # 1 + C_a (HydroDyn SimplCa 1.0)
cd_coef: 1.0              # HydroDyn SimplCd 1.0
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
