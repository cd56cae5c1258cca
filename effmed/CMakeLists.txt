# effmed/: effective-medium viscosity models (issue 4), integrated with
# SUNDIALS CVODE (GSL rk8pd as the explicit baseline).  Public header:
# effmed.h; everything else is private to the module.
add_library(rc_effmed STATIC
  effmed_table.c effmed_model.c effmed_solve.c effmed_closed.c effmed_toy.c
  effmed_wp.c effmed_compare.c sun_compat.c)
target_include_directories(rc_effmed PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rc_effmed PUBLIC
  SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
  SUNDIALS::sunlinsoldense GSL::gsl rc_common m)
