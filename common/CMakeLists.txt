add_library(rc_common STATIC
  rc_status.c rc_csv.c rc_range.c rc_stats.c rc_series.c rc_provenance.c rc_scene.c
  rc_output.c rc_h5.c rc_progress.c rc_scene_diff.c rc_fixsum.c rc_file_block.c)
# rc_par.h: MPI in the MPI build, a one-rank stand-in otherwise (no mpi.h)
if(RHEOCAP_MPI)
  target_sources(rc_common PRIVATE rc_par_mpi.c)
  target_link_libraries(rc_common PUBLIC MPI::MPI_C)
else()
  target_sources(rc_common PRIVATE rc_par_serial.c)
endif()
target_include_directories(rc_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                            ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rc_common PUBLIC PkgConfig::INIH PkgConfig::CJSON
                      hdf5::hdf5 hdf5::hdf5_hl ZLIB::ZLIB m)
add_dependencies(rc_common rc_version)
