# aero: BEM rotor, wind fields, pitch actuators (src/aero).
owt_test(aero_bem test_aero_bem.c LIBS owt_aero TIMEOUT 60)
owt_test(aero_bem_rigid test_aero_bem_rigid.c LIBS owt_aero TIMEOUT 120)
owt_test(aero_wind test_aero_wind.c LIBS owt_aero TIMEOUT 60)
# the batch wind sampler (owt_wind_sample_n) against the per-point one, bit for bit (issue 18)
owt_test(aero_wind_sample test_aero_wind_sample.c LIBS owt_aero)
owt_test(aero_pitch test_aero_pitch.c LIBS owt_aero)
owt_test(aero_shadow test_aero_shadow.c LIBS owt_aero TIMEOUT 60)
# the `owt-hil wind` command: a small field is written; bad arguments exit with status 2
add_test(NAME aero_cmd_wind COMMAND $<TARGET_FILE:owt-hil> wind --speed 11 --seed 3 --duration 60
         --grid 5 --size 100 --force --out ${CMAKE_BINARY_DIR}/aero_cmd_wind.bts)
add_test(NAME aero_cmd_wind_bad COMMAND sh -c "\"$0\" wind --speed 11 --seed -3 --duration 60 --out /dev/null; test $? -eq 2"
         $<TARGET_FILE:owt-hil>)
owt_test(aero_bem_ref test_aero_bem_ref.c LIBS owt_aero TIMEOUT 600 LABELS accuracy)
# parked rotor, blades at 84 deg, 30 m/s class A turbulence, 60 s: the run completes (before
# the tip-speed-ratio induction weight it diverged at 23.3 s: docs/model-aero.md)
add_test(NAME aero_parked_sim COMMAND $<TARGET_FILE:owt-hil> sim --config ${OWT_SOURCE_DIR}/config/default.yaml
         --duration 60 --set simulation.use_aero=true --set wind.kind=turbulent --set wind.duration_s=70
         --set wind.dt_s=0.1 --set wind.turb_seed=1 --set wind.hub_speed_mps=30
         --set simulation.rotor_speed_rpm=0 --set simulation.pitch_deg=84
         --set simulation.soil_omega1_radps=0.86582 --force --out ${CMAKE_BINARY_DIR}/aero_parked_sim)
# its output folder left over from an earlier (interrupted) run must not fail it: the setup
# leaves a stale summary.json and timeseries.csv.part there, the check after it finds both
# replaced (issue 17)
add_test(NAME aero_parked_sim_leftover COMMAND sh -c "mkdir -p \"$0\" && echo stale > \"$0/summary.json\" && echo stale > \"$0/timeseries.csv.part\""
         ${CMAKE_BINARY_DIR}/aero_parked_sim)
add_test(NAME aero_parked_sim_replaced COMMAND sh -c "grep -q duration_s \"$0/summary.json\" && test ! -e \"$0/timeseries.csv.part\" && tail -n 1 \"$0/timeseries.csv\" | grep -q '^60[,.]'"
         ${CMAKE_BINARY_DIR}/aero_parked_sim)
set_tests_properties(aero_parked_sim_leftover PROPERTIES FIXTURES_SETUP aero_parked_dir)
set_tests_properties(aero_parked_sim_replaced PROPERTIES FIXTURES_CLEANUP aero_parked_dir)
set_tests_properties(aero_parked_sim PROPERTIES FIXTURES_REQUIRED aero_parked_dir)
# issue 4: a 600 s run at 25 m/s, IEC class A turbulence, H = 4 m / T = 12 s wave, SPI on the
# paper's clay (soil damping 0.8 %) completes and its summary holds the whole record
add_test(NAME aero_sim_25mps_600s COMMAND sh -c "rm -rf \"$1\" && \"$0\" sim --config \"$2/config/paper/paper.yaml\" --duration 600 --soil-damping 0.008 --set wind.hub_speed_mps=25 --set simulation.schedule_wind_mps=25 --set wind.duration_s=600 --out \"$1\" && grep -q '\"duration_s\": 600,' \"$1/summary.json\" && tail -n 1 \"$1/timeseries.csv\" | grep -q '^600[,.]'"
         $<TARGET_FILE:owt-hil> ${CMAKE_BINARY_DIR}/aero_sim_25mps_600s ${OWT_SOURCE_DIR})
set_tests_properties(aero_sim_25mps_600s PROPERTIES TIMEOUT 300 LABELS slow)
# the spread solve's held loads against re-solves at moved structural velocities (issue 18)
owt_test(aero_spread test_aero_spread.c LIBS owt_aero TIMEOUT 60)
# the beam torsion's held section angle against a refresh in every call, 120 s (issue 18)
owt_test(aero_tors_hold test_aero_tors_hold.c LIBS owt_struct owt_aero TIMEOUT 120 LABELS accuracy)
owt_test(aero_gauss test_aero_gauss.c LIBS owt_aero TIMEOUT 60)
# the element solve's analytic slopes against differences of its residual (issue 18)
owt_test(aero_slopes test_aero_slopes.c LIBS owt_aero TIMEOUT 60)
