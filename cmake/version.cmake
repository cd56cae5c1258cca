# Provenance: version and git commit are compiled in and echoed into outputs.
find_package(Git QUIET)
set(RHEOCAP_GIT_COMMIT "unknown")
if(GIT_FOUND AND EXISTS "${CMAKE_SOURCE_DIR}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE RHEOCAP_GIT_COMMIT
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT RHEOCAP_GIT_COMMIT)
    set(RHEOCAP_GIT_COMMIT "unknown")
  endif()
endif()
configure_file(${CMAKE_SOURCE_DIR}/common/rc_version.h.in
               ${CMAKE_BINARY_DIR}/generated/rc_version.h @ONLY)
