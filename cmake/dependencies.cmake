# Every dependency is a Debian 12 package; a missing one stops configuration
# with the package to install (scripts/setup.sh installs them all).
macro(rc_require found pkg what)
  if(NOT ${found})
    message(FATAL_ERROR
      "rheocap needs ${what}, which was not found.\n"
      "Install the Debian package: apt-get install ${pkg}\n"
      "(or run scripts/setup.sh, which installs every missing dependency)")
  endif()
endmacro()

find_package(PkgConfig QUIET)
rc_require(PKG_CONFIG_FOUND pkg-config "pkg-config")

find_package(SUNDIALS 6.0 CONFIG QUIET
             COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
rc_require(SUNDIALS_FOUND libsundials-dev "SUNDIALS >= 6 (CVODE)")

find_package(GSL 2.5 QUIET)
rc_require(GSL_FOUND libgsl-dev "GSL >= 2.5")

# libsundials-dev pulls in the OpenMPI flavour of HDF5 as well; the default
# build links the serial one explicitly, the MPI build (RHEOCAP_MPI) the
# OpenMPI one: one binary links one flavour.
if(RHEOCAP_MPI)
  find_package(MPI QUIET COMPONENTS C)
  rc_require(MPI_C_FOUND "libopenmpi-dev openmpi-bin" "MPI for C (OpenMPI)")
  set(HDF5_PREFER_PARALLEL ON)
  find_package(HDF5 QUIET COMPONENTS C HL)
  rc_require(HDF5_FOUND libhdf5-openmpi-dev "HDF5 (parallel C and HL)")
  if(NOT HDF5_IS_PARALLEL)
    message(FATAL_ERROR "RHEOCAP_MPI needs the OpenMPI flavour of HDF5, found the serial one.\n"
                        "Install the Debian package: apt-get install libhdf5-openmpi-dev\n"
                        "(or run scripts/setup.sh --mpi)")
  endif()
else()
  set(HDF5_PREFER_PARALLEL OFF)
  find_package(HDF5 QUIET COMPONENTS C HL)
  rc_require(HDF5_FOUND libhdf5-dev "HDF5 (serial C and HL)")
  if(HDF5_IS_PARALLEL)
    message(STATUS "HDF5 found is the parallel flavour; serial I/O is used")
  endif()
endif()

# zlib: the CRC-32 that seals every HDF5 file rheocap writes (rc_h5.c)
find_package(ZLIB QUIET)
rc_require(ZLIB_FOUND zlib1g-dev "zlib")

pkg_check_modules(LAPACKE QUIET IMPORTED_TARGET lapacke)
rc_require(LAPACKE_FOUND liblapacke-dev "LAPACKE")
find_package(LAPACK QUIET)
rc_require(LAPACK_FOUND libopenblas-dev "LAPACK (OpenBLAS)")

pkg_check_modules(INIH QUIET IMPORTED_TARGET inih)
rc_require(INIH_FOUND libinih-dev "libinih (INI parser)")

pkg_check_modules(CJSON QUIET IMPORTED_TARGET libcjson)
rc_require(CJSON_FOUND libcjson-dev "cJSON")

find_package(OpenMP QUIET COMPONENTS C)
rc_require(OpenMP_C_FOUND "gcc (libgomp)" "OpenMP for C")
