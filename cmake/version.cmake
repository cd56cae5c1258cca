# Provenance: the build identity is compiled in and echoed into every output
# (summary.json "build", run.h5 attributes, `rheocap --version`):
#   commit (full SHA of HEAD), dirty (any change against HEAD, untracked
#   files included, ignored ones not), the SHA-256 of that diff (the diff
#   itself is build/generated/rc_build.diff, so a data script can keep it
#   beside a record), compiler, build type, flags, OpenMP and the versions
#   of SUNDIALS, GSL and HDF5 it was built against.
# The header is regenerated at each build (and rewritten only when its text
# changed), so a binary never reports a stale commit or a stale diff.
set(RC_GENERATED ${CMAKE_BINARY_DIR}/generated)
add_custom_target(rc_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${CMAKE_SOURCE_DIR}
          -DOUT=${RC_GENERATED}/rc_version.h
          -DDIFF_OUT=${RC_GENERATED}/rc_build.diff
          -DFLAGS_FILE=${RC_GENERATED}/rc_build_flags.cmake
          -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/gen_version.cmake
  BYPRODUCTS ${RC_GENERATED}/rc_version.h
  COMMENT "" VERBATIM)

# The compiler and every flag that reaches a source file, written once the
# whole project is configured (the per-target and per-source options exist
# only then).
function(rc_write_build_flags)
  string(TOUPPER "${CMAKE_BUILD_TYPE}" bt)
  set(c_flags "${CMAKE_C_FLAGS} ${CMAKE_C_FLAGS_${bt}}")
  string(STRIP "${c_flags}" c_flags)
  get_directory_property(opts DIRECTORY ${CMAKE_SOURCE_DIR} COMPILE_OPTIONS)
  get_directory_property(defs DIRECTORY ${CMAKE_SOURCE_DIR} COMPILE_DEFINITIONS)
  get_directory_property(lopts DIRECTORY ${CMAKE_SOURCE_DIR} LINK_OPTIONS)
  list(TRANSFORM defs PREPEND "-D")
  list(APPEND opts ${defs})
  list(JOIN opts " " opts)
  list(JOIN lopts " " lopts)
  # Source files with options of their own (e.g. the LBM kernel's -O3).
  set(per_source "")
  foreach(t rc_common rc_lbm rc_membrane rc_effmed rc_jamming rc_bench rheocap)
    if(NOT TARGET ${t})
      continue()
    endif()
    get_target_property(tdir ${t} SOURCE_DIR)
    get_target_property(srcs ${t} SOURCES)
    foreach(src ${srcs})
      if(NOT IS_ABSOLUTE "${src}")
        set(src "${tdir}/${src}")
      endif()
      get_source_file_property(so "${src}" DIRECTORY ${tdir} COMPILE_OPTIONS)
      if(so)
        file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR} "${src}")
        list(JOIN so " " so)
        list(APPEND per_source "${rel}: ${so}")
      endif()
    endforeach()
  endforeach()
  list(JOIN per_source "; " per_source)
  set(omp "")
  if(OpenMP_C_FOUND)
    set(omp "${OpenMP_C_FLAGS} (OpenMP ${OpenMP_C_VERSION})")
  endif()
  set(text "")
  foreach(pair "COMPILER=${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION} (${CMAKE_C_COMPILER})"
               "BUILD_TYPE=${CMAKE_BUILD_TYPE}" "C_FLAGS=${c_flags}" "OPTIONS=${opts}"
               "SOURCE_OPTIONS=${per_source}" "LINK_OPTIONS=${lopts}" "OPENMP=${omp}"
               "CMAKE=${CMAKE_VERSION}")
    string(FIND "${pair}" "=" eq)
    string(SUBSTRING "${pair}" 0 ${eq} k)
    math(EXPR eq "${eq} + 1")
    string(SUBSTRING "${pair}" ${eq} -1 v)
    string(REPLACE "\\" "\\\\" v "${v}")
    string(REPLACE "\"" "\\\"" v "${v}")
    string(APPEND text "set(RC_BUILD_${k} \"${v}\")\n")
  endforeach()
  file(WRITE ${RC_GENERATED}/rc_build_flags.cmake.new "${text}")
  execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different
                  ${RC_GENERATED}/rc_build_flags.cmake.new ${RC_GENERATED}/rc_build_flags.cmake)
endfunction()
if(CMAKE_VERSION VERSION_LESS 3.19)
  message(FATAL_ERROR "rheocap's build identity needs CMake >= 3.19 (Debian 12 has 3.25)")
endif()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL rc_write_build_flags)
