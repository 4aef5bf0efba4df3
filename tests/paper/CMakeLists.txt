# paper: reproduction of the SPI paper's load cases (tools/reproduce-paper, config/paper/,
# docs/paper-reproduction.md). A smoke test of the --quick variant (60 s records of every
# case, in parallel on 2 cores), labelled slow when the model is slower than a minute.
add_test(NAME paper_reproduce_quick
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_reproduce_quick.sh $<TARGET_FILE:owt-hil>)
set_tests_properties(paper_reproduce_quick PROPERTIES TIMEOUT 900 LABELS slow
  ENVIRONMENT "OWT_SOURCE_DIR=${OWT_SOURCE_DIR}")
