add_library(rc_lbm STATIC lbm_scene.c)
target_include_directories(rc_lbm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rc_lbm PUBLIC rc_common OpenMP::OpenMP_C m)
