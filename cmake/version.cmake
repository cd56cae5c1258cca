# Provenance: version and git commit are compiled in and echoed into every
# output.  The header is regenerated at each build (and rewritten only when
# the commit changed), so a binary never reports a stale commit.
add_custom_target(rc_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${CMAKE_SOURCE_DIR}
          -DOUT=${CMAKE_BINARY_DIR}/generated/rc_version.h
          -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/gen_version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/rc_version.h
  COMMENT "" VERBATIM)
