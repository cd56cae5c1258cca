file(GLOB RC_MEMBRANE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(rc_membrane STATIC ${RC_MEMBRANE_SOURCES})
target_include_directories(rc_membrane PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rc_membrane PUBLIC rc_common GSL::gsl PkgConfig::LAPACKE
                      LAPACK::LAPACK OpenMP::OpenMP_C m)
target_compile_options(rc_membrane PRIVATE -fno-math-errno)
