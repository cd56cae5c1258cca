cmake_minimum_required(VERSION 3.18)
project(rheocap VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RHEOCAP_WERROR   "Treat warnings as errors (CI)" OFF)
option(RHEOCAP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(RHEOCAP_NATIVE   "Optimise for this CPU (-march=native)" ON)
option(RHEOCAP_MPI      "Build against OpenMPI and parallel HDF5: the fluid is cut over MPI ranks (scripts/build.sh --mpi)" OFF)
option(RHEOCAP_FUZZ     "Build the libFuzzer harnesses of tests/fuzz (clang; implies the sanitizers)" OFF)

include(cmake/dependencies.cmake)
include(cmake/version.cmake)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
# M_PI, clock_gettime, strdup are POSIX/XSI, not ISO C17.
add_compile_definitions(_DEFAULT_SOURCE)
if(RHEOCAP_WERROR)
  add_compile_options(-Werror)
endif()
if(RHEOCAP_FUZZ)
  # Every module is instrumented for coverage, ASan and UBSan; only the
  # harnesses link libFuzzer's main (tests/fuzz/CMakeLists.txt).
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RHEOCAP_FUZZ needs clang (libFuzzer): configure with CC=clang-14 "
                        "(scripts/setup.sh --fuzz installs it; scripts/fuzz.sh does both)")
  endif()
  set(RHEOCAP_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link -g)
endif()
if(RHEOCAP_NATIVE AND NOT RHEOCAP_SANITIZE)
  add_compile_options(-march=native)
endif()
if(RHEOCAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(common)
add_subdirectory(lbm)
add_subdirectory(membrane)
add_subdirectory(effmed)
add_subdirectory(jamming)
add_subdirectory(bench)
add_subdirectory(cli)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
