# aero.yaml: BEM rotor of the IEA 22-MW reference turbine (owt/aero.h, docs/model-aero.md).
# Data: IEA-22-280-RWT, https://github.com/IEAWindSystems/IEA-22-280-RWT at commit 57979ec
# (Apache-2.0), AeroDyn15 blade and polars and the OpenFAST/HAWC2 steady states, as CSV
# extracts of the IEA-22-280-RWT data set (sources: config/iea22/MANIFEST.tsv) (blade_aero.csv, airfoils/AFnn.csv,
# steady_state.csv, steady_state_hawc2.csv; see that folder's README.md).
blade_file: iea22/blade_aero.csv          # 59 AeroDyn stations: r, chord, twist, prebend, airfoil
airfoil_dir: iea22/airfoils               # AF00..AF58.csv: alpha_deg, cl, cd, cm (360 deg)
schedule_file: iea22/steady_state.csv     # OpenFAST steady states 3-24 m/s
schedule_extend_file: iea22/steady_state_hawc2.csv  # rows beyond 24 m/s (the 25 m/s point)
hub_height_m: 170.0
hub_radius_m: 4.2
tip_radius_m: 142.0
precone_deg: 4.0                          # upwind cone (ElastoDyn PreCone = -4)
prebend: true                             # BlCrvAC slope adds to the local cone angle
shaft_tilt_deg: 6.0                       # rotor axis nose up (ElastoDyn ShftTilt = -6; = turbine.shaft_tilt_deg)
hub_x_m: -14.0                            # apex from the tower axis (turbine.csv overhang_horizontal, upwind)
blade_deflection_geometry: true           # flap displacement and slope move the element and its normal
tower_shadow: true                        # AeroDyn TwrPotent = 1: potential flow round the tower
# tower outer diameter (the IEA-22 data set tower.csv, windIO: z_above_msl_m, outer_diameter_m)
tower_diameter_z_m: [15, 18.19, 23.23, 28.27, 33.31, 38.35, 43.39, 48.44, 53.48, 58.52, 63.56, 68.6, 73.64, 78.68, 83.72, 88.77, 93.81, 98.85, 103.9, 108.9, 114, 119, 124.1, 129.1, 134.1, 139.2, 144.2, 149.3, 154.3, 159.3, 164.4]
tower_diameter_m: [10, 10, 10, 9.912, 9.799, 9.683, 9.565, 9.444, 9.32, 9.194, 9.064, 8.931, 8.794, 8.654, 8.51, 8.361, 8.207, 8.049, 7.885, 7.715, 7.538, 7.353, 7.161, 6.954, 6.747, 6.494, 6.171, 6, 6, 6, 6]
air_density_kgpm3: 1.225
bem_model: legacy                         # legacy: CCBlade (AeroDyn BEM_Mod 1); polar: AeroDyn BEM_Mod 2
tip_loss: true
hub_loss: true
prandtl_table_count: 1024                 # tip x hub factor per element at 1025 inflow angles over 0-90 deg, linear between (legacy BEM); 0: evaluated in every residual (docs/model-aero.md)
induction_off_tsr_ratio: 1.0                    # no induction at tip-speed ratio <= 1 (parked, idling)
induction_full_tsr_ratio: 2.0                   # full BEM from 2 (operation: 4.2 at 25 m/s), smooth between
elements_per_interval_count: 1            # BEM elements per station interval (midpoints)
gauss_panels_count: 6                     # > 0: that many panels of gauss_points_count Gauss-Legendre elements (30 here) instead of the midpoints (0); docs/model-aero.md "Blade discretisation"
gauss_points_count: 5                     # 6 x 4 = 24 was 1.0 % of the std off the exact rotor in nacelle side-side acceleration over 600 s
gauss_panel_width_ratio: 1                # each panel this times as wide as the one before (1: equal; 0.8-0.95 and 1.05-1.1 measured worse than 6 x 5 equal: docs)
torsion_file: iea22/blade_beamdyn_6x6.csv # BeamDyn 6x6: quasi-static blade torsion (see docs)
torsion_passes_count: 2                   # twist updates per call (the twist carries over calls; with the spread the last pass gives the loads only)
torsion_model: beam                       # the 6x6's shear coupling with the internal forces, centrifugal loads (section: each element's own arm)
bem_spread_hold_s: 0.04                  # the BEM spread over k = 1 + hold / the rotor's step steps (5 at 100 Hz, 41 at 1 kHz): 1/k of the elements solved each step, the others' last solve held at most this long, moved linearly; 0: every element every step (ctest spread, spread_hold)
torsion_angle_hold_s: 0.1               # beam torsion with the spread: the section angle's products in the torque refreshed every 1 + hold / step calls per blade (11 at 100 Hz), held between; 0: every call (docs/model-aero.md "Blade torsion")
aero_centre: quarter_chord                # lift/drag act at 1/4 c: AeroDyn's AC line in the IEA-22
                                          # deck (BlSwpAC, BlCrvAC); reference_axis: on the pitch axis
gen_torque_rated_Nm: 31.2197e6            # ServoDyn VS_RtTq; region 2 gain: rated / rated speed^2
gen_efficiency_ratio: 0.954               # electrical / shaft power (IEA-22 DISCON.IN VS_GenEff)
pitch:
  natural_freq_Hz: 1.0                    # ROSCO IEA-22 actuator model
  damping_ratio: 0.707
  rate_max_degps: 2.0
  pos_min_deg: -4.01                      # ROSCO PC_MinPit
  pos_max_deg: 89.95                      # ROSCO PC_MaxPit
  substep_max_s: 0.001
