# jamming/: GSL fits of the jamming picture (HB, yield stress, contact model,
# power law, Olsson-Teitel collapse).  jam.h is the public header.
add_library(rc_jamming STATIC
  jam_nlfit.c jam_fit.c jam_etable.c
  jam_hb.c jam_yield.c jam_contact.c jam_powerlaw.c jam_collapse.c)
target_include_directories(rc_jamming PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rc_jamming PUBLIC GSL::gsl rc_common m)
