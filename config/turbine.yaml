# IEA 22-MW monopile turbine: structural model (owt/model.h, docs/model.md).
# Sources (IEA-22-280-RWT extracts in config/iea22/, listed in its MANIFEST.tsv and README.md):
#   blade_table          iea22/blade_struct.csv     (ElastoDyn blade: mass/length, flap/edge EI)
#   tower_table          iea22/tower_elastodyn.csv  (ElastoDyn tower: mass/length, FA/SS EI)
#   monopile_table       iea22/monopile_subdyn.csv  (SubDyn members, mudline -34 m to TP +15 m)
#   embedded_pile_table  iea22/monopile.csv         (windIO monopile; rows below the mudline)
#   lumped masses, drivetrain inertia, heights: iea22 turbine.csv (ElastoDyn/SubDyn values)
# Heights are above mean sea level.
pile_tip_m: -79.0
mudline_m: -34.0
# Bottom of the flexible member: -34 (mudline, matches the published 0.16 Hz) or 15 (the
# paper's tower on a rigid pile up to the transition piece).
flex_base_m: -34.0
tower_top_m: 164.386
hub_height_m: 170.0
tower_base_m: 15.0
hub_radius_m: 4.2
blade_table: iea22/blade_struct.csv
tower_table: iea22/tower_elastodyn.csv
monopile_table: iea22/monopile_subdyn.csv
embedded_pile_table: iea22/monopile.csv
# Mode shapes: the paper's eq (4) (tower) and eq (8) (phi2x flap, phi2y edge), h^2..h^6.
tower_shape_coef: [0.8689, 0.2205, -0.0908, 0.1167, -0.1154]
flap_shape_coef: [0.3627, 2.5337, -3.5772, 2.3760, -0.6952]
edge_shape_coef: [0.0622, 1.7254, -3.2452, 4.7131, -2.2555]
water_density_kgpm3: 1025.0
added_mass_coef: 1.0          # turbine.csv morison_Ca (HydroDyn); on the column mudline..MSL
flooded_to_m: 0.0             # turbine.csv monopile_flooded_to
drivetrain_inertia_kgm2: 707394892.2   # rotor + generator about the shaft (turbine.csv)
# The RNA as a rigid body on the tower top (docs/model.md 2a): the points above the top
# translate and rotate with the tower-top slope, with their CM offsets from the yaw axis
# (x downwind, y to the left) and inertias about their CM; the rotor apex sits hub_x_m
# from the yaw axis. false: the paper's point masses on the tower axis (config/paper/).
rna_rigid: true
hub_x_m: -14.0                # turbine.csv overhang_horizontal (upwind); apex 5.614 m above the top
shaft_tilt_deg: 6.0           # turbine.csv shaft_tilt (nose up); with rna_rigid only
precone_deg: 4.0              # turbine.csv precone (upwind); the same as config/aero.yaml
lumped_masses:
  # turbine.csv nacelle_mass, nacelle_cm_x / _y / _z (ElastoDyn NacCMxn/yn/zn above the top),
  # nacelle_inertia_cm_xx / _yy (windIO system_inertia about the nacelle CM)
  - {name: nacelle, mass_kg: 821239.8005, z_m: 168.6508, x_m: -5.847042766, y_m: -0.1665313909,
     inertia_xx_kgm2: 11242533.97, inertia_yy_kgm2: 14539734.27}
  # turbine.csv hub_mass at the apex, hub_inertia_transverse (its spin inertia is part of
  # drivetrain_inertia_kgm2, which rides the roll)
  - {name: hub, mass_kg: 120447.7022, z_m: 170.0, x_m: -14.0, inertia_yy_kgm2: 1198002.426}
  - {name: yaw_bearing, mass_kg: 28740.99049, z_m: 164.386}
  - {name: transition_piece, mass_kg: 100000.0, z_m: 15.0}
# Structural damping of the first tower mode (full system, docs/design.md 5: ~0.1 %) and blades.
tower_damping_fa_ratio: 0.001
tower_damping_ss_ratio: 0.001
blade_flap_damping_ratio: 0.005
blade_edge_damping_ratio: 0.005
gravity_mps2: 9.80665
blade_gravity: true
p_delta: true
rotor: true
gauss_per_segment_count: 4
gauss_per_blade_interval_count: 3
damper:
  enabled: false
  mass_kg: 20000.0
  stiffness_Npm: 20000.0
  damping_Nspm: 5000.0
  stroke_m: 2.0
  stop_stiffness_Npm: 1.0e8
  z_m: 164.386
