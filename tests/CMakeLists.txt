# Every tests/<dir>/test_*.c is one ctest test, linked with every module
# library.  Labels: "quick" (run everywhere, also under the sanitizers) or,
# for files named test_*_long.c, "validation" (long physics checks, run by
# `ctest -L validation`, see README).  A folder may add its own CMakeLists.txt
# (included after the automatic tests) for tests that need arguments.
set(RC_TEST_LIBS)
foreach(lib rc_lbm rc_membrane rc_effmed rc_jamming rc_bench rc_common)
  if(TARGET ${lib})
    list(APPEND RC_TEST_LIBS ${lib})
  endif()
endforeach()

file(GLOB RC_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${RC_TEST_DIRS})
  if(NOT IS_DIRECTORY ${d})
    continue()
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${d}/test_*.c)
  foreach(src ${srcs})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE ${RC_TEST_LIBS} GSL::gsl m)
    add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${d})
    if(name MATCHES "_long$")
      set_tests_properties(${name} PROPERTIES LABELS validation TIMEOUT 3600)
    else()
      set_tests_properties(${name} PROPERTIES LABELS quick TIMEOUT 600)
    endif()
    set_tests_properties(${name} PROPERTIES ENVIRONMENT
      "RHEOCAP=${CMAKE_BINARY_DIR}/rheocap;RHEOCAP_SOURCE=${CMAKE_SOURCE_DIR}")
  endforeach()
  if(EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
