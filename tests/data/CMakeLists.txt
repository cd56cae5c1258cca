# Provenance of the shipped data (docs/eta_in.md, "Provenance"): python
# tests, quick.  check_records walks every record and summary under data/
# and needs the git history (a full clone); test_freeze runs a tiny sweep
# with a frozen copy of the built rheocap; test_script_help asks every
# script under scripts/ for --help.
find_program(RC_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT RC_PYTHON3)
  find_program(RC_PYTHON3 NAMES python3)
endif()
if(RC_PYTHON3)
  add_test(NAME check_records
           COMMAND ${RC_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_records.py ${CMAKE_SOURCE_DIR})
  add_test(NAME test_freeze
           COMMAND ${RC_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_freeze.py ${CMAKE_SOURCE_DIR}
                   $<TARGET_FILE:rheocap>
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  add_test(NAME test_dense_jamming
           COMMAND ${RC_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_dense_jamming.py ${CMAKE_SOURCE_DIR}
                   $<TARGET_FILE:rheocap>)
  add_test(NAME test_script_help
           COMMAND ${RC_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_script_help.py ${CMAKE_SOURCE_DIR})
  set_tests_properties(check_records test_freeze test_dense_jamming test_script_help PROPERTIES LABELS quick
                       TIMEOUT 120)
else()
  message(WARNING "python3 not found: the data provenance tests (tests/data) are not run")
endif()
