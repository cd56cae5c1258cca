# The `mpi` label: only with the MPI build (RHEOCAP_MPI).  Every test runs
# under mpirun on 1-4 ranks, oversubscribed (a 2-core machine runs 4) and
# allowed as root (CI); -q keeps OpenMPI's banner out of the one-line
# errors the tests read.  mpi_yield_when_idle: a rank waiting for a message
# gives its core away instead of spinning, which matters with more ranks
# (and other jobs) than cores.
if(NOT RHEOCAP_MPI)
  return()
endif()

set(RC_MPIRUN ${MPIEXEC_EXECUTABLE} -q --oversubscribe --allow-run-as-root --mca mpi_yield_when_idle 1)

add_executable(rc_mpi_same rc_mpi_same.c)
target_include_directories(rc_mpi_same PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(rc_mpi_same PRIVATE rc_common)

add_executable(rc_fold_cells rc_fold_cells.c)
target_link_libraries(rc_fold_cells PRIVATE rc_common)

add_executable(mpi_lattice_check mpi_lattice_check.c)
target_link_libraries(mpi_lattice_check PRIVATE ${RC_TEST_LIBS} m)

add_executable(mpi_par_check mpi_par_check.c)
target_link_libraries(mpi_par_check PRIVATE rc_common m)

# Everything the `mpi` label runs, as one target: CI builds this and no
# more, so a helper added to a test is built without editing .ci/run (a
# helper missing from CI's hand-written list failed stop 25).
add_custom_target(rc_mpi_test_tools)
add_dependencies(rc_mpi_test_tools rheocap rc_mpi_same rc_fold_cells mpi_lattice_check
                 mpi_par_check)

foreach(np 1 2 3 4)
  add_test(NAME mpi_lattice_np${np}
           COMMAND ${RC_MPIRUN} ${MPIEXEC_NUMPROC_FLAG} ${np} $<TARGET_FILE:mpi_lattice_check>)
  set_tests_properties(mpi_lattice_np${np} PROPERTIES LABELS mpi TIMEOUT 300)
  add_test(NAME mpi_par_np${np}
           COMMAND ${RC_MPIRUN} ${MPIEXEC_NUMPROC_FLAG} ${np} $<TARGET_FILE:mpi_par_check>)
  set_tests_properties(mpi_par_np${np} PROPERTIES LABELS mpi TIMEOUT 60)
endforeach()

# cells: the serial build's binary, for the trajectory comparison (CI
# builds it first in build/; skipped with a line when it is not there)
set(RHEOCAP_SERIAL_BINARY "${CMAKE_SOURCE_DIR}/build/rheocap" CACHE FILEPATH
    "serial rheocap the mpi cell tests compare trajectories against")
foreach(mode shear periodic poiseuille hybrid guard restart refuse cells multi cells_restart
        cells_guard signal squeeze)
  add_test(NAME mpi_scene_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_scenes.sh ${mode}
                   ${CMAKE_BINARY_DIR}/rheocap $<TARGET_FILE:rc_mpi_same>
                   $<TARGET_FILE:rc_fold_cells>
                   ${CMAKE_CURRENT_SOURCE_DIR}/scenes ${CMAKE_CURRENT_BINARY_DIR}/out_${mode}
                   ${RC_MPIRUN})
  set_tests_properties(mpi_scene_${mode} PROPERTIES LABELS mpi TIMEOUT 600
                       ENVIRONMENT "RHEOCAP_SERIAL=${RHEOCAP_SERIAL_BINARY}")
endforeach()
