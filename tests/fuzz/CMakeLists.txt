# Fuzz harnesses (docs/reliability.md, "Fuzzing").  Each target T is
# fuzz_T.c + fuzz_util.c, linked with the CLI sources, and is built twice:
#  - fuzz_replay_T, with any compiler: replay_main.c gives every file of
#    corpus/T and crashes/T to the harness.  A quick ctest, so the corpora
#    and every input that once crashed run in CI (and under its ASan build).
#  - fuzz_T, only with -DRHEOCAP_FUZZ=ON (clang): the libFuzzer binary that
#    scripts/fuzz.sh runs.
set(RC_FUZZ_TARGETS scene eta_in fit off)
# The command-line front end without its main(): the harnesses call the
# commands' own functions (scene_args_load, cmd_fit), and fuzz_util.c
# stands in for cli_fail.
set(RC_CLI ${CMAKE_SOURCE_DIR}/cli)
file(GLOB RC_FUZZ_CLI_SOURCES CONFIGURE_DEPENDS ${RC_CLI}/*.c)
list(REMOVE_ITEM RC_FUZZ_CLI_SOURCES ${RC_CLI}/rheocap.c)
add_library(rc_fuzz_cli STATIC ${RC_FUZZ_CLI_SOURCES})
target_include_directories(rc_fuzz_cli PUBLIC ${RC_CLI})
target_compile_definitions(rc_fuzz_cli PRIVATE RHEOCAP_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
# rc_common calls SUNDIALS (rc_provenance.c) but does not link it: named
# after it here so that a static link resolves it.
target_link_libraries(rc_fuzz_cli PUBLIC ${RC_TEST_LIBS} SUNDIALS::cvode GSL::gsl m)

foreach(t ${RC_FUZZ_TARGETS})
  set(srcs fuzz_${t}.c fuzz_util.c)
  set(replay_args ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${t})
    list(APPEND replay_args ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${t})
  endif()
  add_executable(fuzz_replay_${t} replay_main.c ${srcs})
  target_include_directories(fuzz_replay_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_replay_${t} PRIVATE rc_fuzz_cli)
  add_test(NAME fuzz_replay_${t} COMMAND fuzz_replay_${t} ${replay_args})
  set_tests_properties(fuzz_replay_${t} PROPERTIES LABELS quick TIMEOUT 300)
  if(RHEOCAP_FUZZ)
    add_executable(fuzz_${t} ${srcs})
    target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(fuzz_${t} PRIVATE rc_fuzz_cli)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endif()
endforeach()
