# owt_struct: structural model, soil p-y springs, waves, integrators, modal analysis, simulator.
set(OWT_STRUCT_SOURCES model.c model_cfg.c modal.c sim.c soil.c wave.c
    integ.c integ_rk4.c integ_sun.c integ_arkode.c integ_cvode.c)
set(OWT_STRUCT_LIBS owt_core SUNDIALS::arkode_shared SUNDIALS::cvode_shared
    SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
    PkgConfig::LAPACKE PkgConfig::FFTW3)
# The BEM rotor is optional at build time: linked when src/aero exists.
if(EXISTS ${OWT_SOURCE_DIR}/src/aero/CMakeLists.txt)
  list(APPEND OWT_STRUCT_LIBS owt_aero)
endif()
owt_library(struct SOURCES ${OWT_STRUCT_SOURCES} LIBS ${OWT_STRUCT_LIBS})
if(EXISTS ${OWT_SOURCE_DIR}/src/aero/CMakeLists.txt)
  target_compile_definitions(owt_struct PUBLIC OWT_HAVE_AERO=1)
endif()

foreach(t model integ modal sim contract initial rna harmonics steady)
  if(EXISTS ${OWT_SOURCE_DIR}/tests/struct/test_${t}.c)
    owt_test(${t} ${OWT_SOURCE_DIR}/tests/struct/test_${t}.c LIBS owt_struct TIMEOUT 120)
  endif()
endforeach()
# aero coupling per step vs per stage (needs the BEM rotor)
if(EXISTS ${OWT_SOURCE_DIR}/src/aero/CMakeLists.txt AND EXISTS ${OWT_SOURCE_DIR}/tests/struct/test_coupling.c)
  owt_test(coupling ${OWT_SOURCE_DIR}/tests/struct/test_coupling.c LIBS owt_struct TIMEOUT 600)
endif()
foreach(t soil wave)
  if(EXISTS ${OWT_SOURCE_DIR}/tests/struct/test_${t}.c)
    owt_test(${t} ${OWT_SOURCE_DIR}/tests/struct/test_${t}.c LIBS owt_struct)
  endif()
endforeach()
# `owt-hil modal` / `owt-hil sim` end to end (needs the app target).
if(EXISTS ${OWT_SOURCE_DIR}/src/app/cmd_sim.c)
  add_test(NAME struct_cmd COMMAND sh ${OWT_SOURCE_DIR}/tests/struct/test_cmd.sh $<TARGET_FILE:owt-hil>)
  set_tests_properties(struct_cmd PROPERTIES TIMEOUT 120
    ENVIRONMENT "OWT_SOURCE_DIR=${OWT_SOURCE_DIR};OWT_DATA_DIR=${OWT_DATA_DIR}")
endif()
# tools/campbell: the Campbell sweep (owt-hil modal --mbc over wind speeds), 3 speeds; the CSV
# has every speed's modes, the tower fore-aft mode damped by the rotor, the plot is written
add_test(NAME struct_campbell COMMAND sh -c "rm -rf \"$1\" && OWT_HIL=\"$0\" \"$2/tools/campbell\" --speeds 5:15:5 --out \"$1\" && test $(grep -c ',tower_fa_1,' \"$1/campbell.csv\") -eq 3 && awk -F, '$3==\"tower_fa_1\" && $5 < 0.03 {bad=1} END {exit bad}' \"$1/campbell.csv\" && { ! command -v gnuplot >/dev/null || test $(wc -c < \"$1/campbell.png\") -gt 20000; }"
         $<TARGET_FILE:owt-hil> ${CMAKE_BINARY_DIR}/struct_campbell ${OWT_SOURCE_DIR})
set_tests_properties(struct_campbell PROPERTIES TIMEOUT 300)
