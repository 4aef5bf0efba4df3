# The paper's BEM rotor of the IEA 22-MW reference turbine (owt/aero.h, docs/model-aero.md,
# docs/paper-reproduction.md): no shaft tilt, no tower shadow, rigid blade geometry, as in
# the paper. config/aero.yaml is the full model (tilt 6 deg, tower shadow, deflected blades).
# Data: IEA-22-280-RWT, https://github.com/IEAWindSystems/IEA-22-280-RWT at commit 57979ec
# (Apache-2.0), AeroDyn15 blade and polars and the OpenFAST/HAWC2 steady states, as CSV
# extracts of the IEA-22-280-RWT data set (sources: config/iea22/MANIFEST.tsv) (blade_aero.csv, airfoils/AFnn.csv,
# steady_state.csv, steady_state_hawc2.csv; see that folder's README.md).
blade_file: ../iea22/blade_aero.csv          # 59 AeroDyn stations: r, chord, twist, prebend, airfoil
airfoil_dir: ../iea22/airfoils               # AF00..AF58.csv: alpha_deg, cl, cd, cm (360 deg)
schedule_file: ../iea22/steady_state.csv     # OpenFAST steady states 3-24 m/s
schedule_extend_file: ../iea22/steady_state_hawc2.csv  # rows beyond 24 m/s (the 25 m/s point)
hub_height_m: 170.0
hub_radius_m: 4.2
tip_radius_m: 142.0
precone_deg: 4.0                          # upwind cone (ElastoDyn PreCone = -4)
prebend: true                             # BlCrvAC slope adds to the local cone angle
air_density_kgpm3: 1.225
tip_loss: true
hub_loss: true
induction_off_tsr_ratio: 1.0                    # no induction at tip-speed ratio <= 1 (parked, idling)
induction_full_tsr_ratio: 2.0                   # full BEM from 2 (operation: 4.2 at 25 m/s), smooth between
elements_per_interval_count: 1            # BEM elements per station interval (midpoints)
torsion_file: ../iea22/blade_beamdyn_6x6.csv # GJ = K66: quasi-static blade torsion (see docs)
torsion_passes_count: 2                   # twist updates per call (the twist carries over calls)
aero_centre: reference_axis               # lift/drag act on the pitch axis, as AeroDyn's AC line in
                                          # the IEA-22 deck (quarter_chord: 1/4 c; docs/model-aero.md)
gen_torque_rated_Nm: 31.2197e6            # ServoDyn VS_RtTq; region 2 gain: rated / rated speed^2
pitch:
  natural_freq_Hz: 1.0                    # ROSCO IEA-22 actuator model
  damping_ratio: 0.707
  rate_max_degps: 2.0
  pos_min_deg: -4.01                      # ROSCO PC_MinPit
  pos_max_deg: 89.95                      # ROSCO PC_MaxPit
  substep_max_s: 0.001
