# struct: model, integrators, modal analysis, simulator, soil, waves (src/struct).
foreach(t model integ modal sim contract initial rna harmonics actuators spread damper_tuning fast
    rhs_cost)
  owt_test(${t} test_${t}.c LIBS owt_struct TIMEOUT 120)
endforeach()
# the coupled plant's steady states against the OpenFAST table (44 simulators, ~30 s alone)
owt_test(steady test_steady.c LIBS owt_struct TIMEOUT 600)
# accuracy: long numeric checks whose code paths other tests run too (steady: start: static in
# initial, both bem_models in modal; spread: the default spread solve in sim and harmonics);
# tools/test's sanitizer pass skips the label (docs/dev.md "Test labels")
set_tests_properties(steady spread PROPERTIES LABELS accuracy)
# aero coupling per step vs per stage
owt_test(coupling test_coupling.c LIBS owt_struct TIMEOUT 600)
foreach(t soil wave)
  owt_test(${t} test_${t}.c LIBS owt_struct)
endforeach()
# `owt-hil modal` / `owt-hil sim` end to end
add_test(NAME struct_cmd COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_cmd.sh $<TARGET_FILE:owt-hil>)
set_tests_properties(struct_cmd PROPERTIES TIMEOUT 120
  ENVIRONMENT "OWT_SOURCE_DIR=${OWT_SOURCE_DIR};OWT_DATA_DIR=${OWT_DATA_DIR}")
# tools/campbell: the Campbell sweep (owt-hil modal --mbc over wind speeds), 3 speeds; the CSV
# has every speed's modes, the tower fore-aft mode damped by the rotor, the plot is written
add_test(NAME struct_campbell COMMAND sh -c "rm -rf \"$1\" && OWT_HIL=\"$0\" \"$2/tools/campbell\" --speeds 5:15:5 --out \"$1\" && test $(grep -c ',tower_fa_1,' \"$1/campbell.csv\") -eq 3 && awk -F, '$3==\"tower_fa_1\" && $5 < 0.03 {bad=1} END {exit bad}' \"$1/campbell.csv\" && { ! command -v gnuplot >/dev/null || test $(wc -c < \"$1/campbell.png\") -gt 20000; }"
         $<TARGET_FILE:owt-hil> ${CMAKE_BINARY_DIR}/struct_campbell ${OWT_SOURCE_DIR})
set_tests_properties(struct_campbell PROPERTIES TIMEOUT 300)
# spread: three 120 s runs of the full plant (~40 s on an idle core; 120 s was reached on the
# loaded shared machine)
set_tests_properties(spread PROPERTIES TIMEOUT 300)
# the spread solve's k from aero.bem_spread_hold_s at 100 Hz, 1 kHz, sub-steps (issue 18)
owt_test(spread_hold test_spread_hold.c LIBS owt_struct TIMEOUT 60)
