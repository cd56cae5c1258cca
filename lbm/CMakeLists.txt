add_library(rc_lbm STATIC lbm_scene.c lbm_lattice.c lbm_kernel.c lbm_walls.c lbm_stress.c lbm_snapshot.c lbm_run.c lbm_derive.c lbm_ibm.c lbm_cells.c lbm_glue.c lbm_bulk.c
  lbm_balance.c lbm_mpi_decomp.c lbm_mpi_halo.c lbm_mpi_lattice.c lbm_mpi_reduce.c lbm_mpi_field.c lbm_ibm_mpi.c lbm_ibm_route.c
  lbm_cells_par.c)
target_include_directories(rc_lbm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rc_lbm PUBLIC rc_membrane rc_common OpenMP::OpenMP_C m)
# The kernel is the hot loop: let the compiler vectorise it fully.
set_source_files_properties(lbm_kernel.c PROPERTIES COMPILE_OPTIONS "-O3;-ffp-contract=fast")
# Cell placement (the dry packer is in membrane/); it reads the shipped
# phi_eff/phi_bare tables.
target_sources(rc_lbm PRIVATE lbm_placement.c)
target_compile_definitions(rc_lbm PRIVATE RHEOCAP_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
