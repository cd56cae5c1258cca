file(GLOB RHEOCAP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(rc_bench STATIC ${RHEOCAP_BENCH_SOURCES})
target_include_directories(rc_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
foreach(lib rc_lbm rc_membrane rc_effmed rc_jamming rc_common)
  if(TARGET ${lib})
    target_link_libraries(rc_bench PUBLIC ${lib})
  endif()
endforeach()
target_link_libraries(rc_bench PUBLIC OpenMP::OpenMP_C)
target_compile_definitions(rc_bench PRIVATE RHEOCAP_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
if(RHEOCAP_MPI)
  # bench mpi starts the MPI runs it times itself
  target_compile_definitions(rc_bench PRIVATE RHEOCAP_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  # Its peer, Palabos (Debian's libplb-dev, scripts/setup.sh --palabos): a
  # C++ program built only on request (`cmake --build build-mpi --target
  # palabos_couette`: about 25 s of one core), never by `all`, so neither
  # the builds nor CI need Palabos or a C++ compiler.
  find_path(RHEOCAP_PALABOS_INCLUDE palabos3D.h PATH_SUFFIXES palabos)
  find_library(RHEOCAP_PALABOS_LIB plb)
  include(CheckLanguage)
  check_language(CXX)
  set(peer ${CMAKE_CURRENT_BINARY_DIR}/palabos_couette)
  target_compile_definitions(rc_bench PRIVATE RHEOCAP_PALABOS_PEER="${peer}")
  if(RHEOCAP_PALABOS_INCLUDE AND RHEOCAP_PALABOS_LIB AND CMAKE_CXX_COMPILER)
    enable_language(CXX)
    find_package(MPI REQUIRED COMPONENTS CXX)
    add_executable(palabos_couette EXCLUDE_FROM_ALL peers/palabos_couette.cpp)
    set_target_properties(palabos_couette PROPERTIES CXX_STANDARD 11
                          RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    target_include_directories(palabos_couette SYSTEM PRIVATE ${RHEOCAP_PALABOS_INCLUDE}
                               /usr/include/eigen3)
    target_compile_definitions(palabos_couette PRIVATE PLB_MPI_PARALLEL)
    target_compile_options(palabos_couette PRIVATE -O3 -w)
    target_link_libraries(palabos_couette PRIVATE ${RHEOCAP_PALABOS_LIB} tinyxml MPI::MPI_CXX)
  endif()
endif()
