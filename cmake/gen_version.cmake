# Writes rc_version.h: version, commit, dirty flag and diff hash of the
# source tree at build time, and the build flags of rc_build_flags.cmake.
# "Dirty" is any difference between the working tree and HEAD, untracked
# (not ignored) files included: such a binary is not reproducible from the
# commit alone.  The diff (git diff --binary HEAD over a throw-away copy of
# the index, so the repository's own index is never touched) goes to
# DIFF_OUT and its SHA-256 into the binary.
set(sha "unknown")
set(commit "unknown")
set(dirty 0)
set(diff_sha "")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${SRC_DIR}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD
                  WORKING_DIRECTORY ${SRC_DIR} OUTPUT_VARIABLE s
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --git-path index
                  WORKING_DIRECTORY ${SRC_DIR} OUTPUT_VARIABLE index
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(s)
    set(sha "${s}")
    string(SUBSTRING "${s}" 0 12 commit)
    get_filename_component(dir "${OUT}" DIRECTORY)
    set(tmp_index "${dir}/rc_version.index")
    if(NOT IS_ABSOLUTE "${index}")
      set(index "${SRC_DIR}/${index}")
    endif()
    if(EXISTS "${index}")
      # a copy keeps the stat cache (fast); the repository's index is only read
      execute_process(COMMAND ${CMAKE_COMMAND} -E copy "${index}" "${tmp_index}")
    else()
      file(REMOVE "${tmp_index}")
    endif()
    set(envi ${CMAKE_COMMAND} -E env GIT_INDEX_FILE=${tmp_index})
    execute_process(COMMAND ${envi} ${GIT_EXECUTABLE} add -A
                    WORKING_DIRECTORY ${SRC_DIR} RESULT_VARIABLE r1
                    OUTPUT_QUIET ERROR_QUIET)
    execute_process(COMMAND ${envi} ${GIT_EXECUTABLE} -c core.quotepath=off
                            diff --cached --binary --no-color --no-ext-diff HEAD
                    WORKING_DIRECTORY ${SRC_DIR} RESULT_VARIABLE r2
                    OUTPUT_FILE "${DIFF_OUT}.new" ERROR_QUIET)
    file(REMOVE "${tmp_index}")
    file(SIZE "${DIFF_OUT}.new" n)
    if(NOT r1 EQUAL 0 OR NOT r2 EQUAL 0)
      # The diff could not be made: the binary is dirty with an unknown diff.
      set(dirty 1)
      set(commit "${commit}-dirty")
      file(REMOVE "${DIFF_OUT}.new" "${DIFF_OUT}")
    elseif(n GREATER 0)
      set(dirty 1)
      set(commit "${commit}-dirty")
      file(SHA256 "${DIFF_OUT}.new" diff_sha)
      file(RENAME "${DIFF_OUT}.new" "${DIFF_OUT}")
    else()
      file(REMOVE "${DIFF_OUT}.new" "${DIFF_OUT}")
    endif()
  endif()
endif()
if(EXISTS "${FLAGS_FILE}")
  include("${FLAGS_FILE}")
endif()
set(text "#ifndef RC_VERSION_H\n#define RC_VERSION_H\n")
foreach(pair "VERSION=${VERSION}" "GIT_COMMIT=${commit}" "GIT_SHA=${sha}"
             "GIT_DIFF_SHA256=${diff_sha}" "COMPILER=${RC_BUILD_COMPILER}"
             "BUILD_TYPE=${RC_BUILD_BUILD_TYPE}" "C_FLAGS=${RC_BUILD_C_FLAGS}"
             "OPTIONS=${RC_BUILD_OPTIONS}" "SOURCE_OPTIONS=${RC_BUILD_SOURCE_OPTIONS}"
             "LINK_OPTIONS=${RC_BUILD_LINK_OPTIONS}" "OPENMP=${RC_BUILD_OPENMP}"
             "CMAKE=${RC_BUILD_CMAKE}")
  string(FIND "${pair}" "=" eq)
  string(SUBSTRING "${pair}" 0 ${eq} k)
  math(EXPR eq "${eq} + 1")
  string(SUBSTRING "${pair}" ${eq} -1 v)
  string(REPLACE "\\" "\\\\" v "${v}")
  string(REPLACE "\"" "\\\"" v "${v}")
  string(APPEND text "#define RHEOCAP_${k} \"${v}\"\n")
endforeach()
string(APPEND text "#define RHEOCAP_GIT_DIRTY ${dirty}\n#endif\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE "${OUT}" "${text}")
endif()
