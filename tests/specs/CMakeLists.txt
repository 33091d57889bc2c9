# Every requirement in specs/requirements.md is cited by a check (KRN-* IDs).
add_test(NAME spec_traceability
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/traceability.cmake)
set_tests_properties(spec_traceability PROPERTIES LABELS "unit;analysis")
