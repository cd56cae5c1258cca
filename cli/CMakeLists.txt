# One executable; sub-command sources are cmd_*.c and run_*.c here, and the
# benchmarks live in bench/.  Every module library that exists is linked.
file(GLOB RHEOCAP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_executable(rheocap ${RHEOCAP_CLI_SOURCES})
target_include_directories(rheocap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
foreach(lib rc_bench rc_lbm rc_membrane rc_effmed rc_jamming rc_common)
  if(TARGET ${lib})
    target_link_libraries(rheocap PRIVATE ${lib})
  endif()
endforeach()
target_link_libraries(rheocap PRIVATE GSL::gsl)
set_target_properties(rheocap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(rheocap PRIVATE RHEOCAP_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
