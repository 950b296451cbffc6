# pavedyn — heavy-vehicle dynamics and jointed concrete pavement damage.
cmake_minimum_required(VERSION 3.25)
project(pavedyn VERSION 0.1.0 DESCRIPTION "Heavy vehicle / rigid pavement dynamics and damage" LANGUAGES C)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CheckLanguage)

# ---------------------------------------------------------------- options
option(PAVEDYN_USE_OPENCL "Build the OpenCL batch backend (PoCL on the CPU, any OpenCL GPU). Default ON." ON)
check_language(CUDA)
if(CMAKE_CUDA_COMPILER)
  set(_pd_cuda_default ON)
else()
  set(_pd_cuda_default OFF)
endif()
option(PAVEDYN_USE_CUDA "Build the CUDA batch backend. Default ON when nvcc is found." ${_pd_cuda_default})
# MPI (issue 11): `mpirun -n N pavedyn run` splits a study's realizations over ranks. Only the
# command-line tool links MPI (host/cli/run_scale.c); the library stays MPI-free (it provides the
# partial-results format the ranks exchange). Default ON when an MPI C compiler wrapper is found.
find_package(MPI QUIET COMPONENTS C)
if(MPI_C_FOUND)
  set(_pd_mpi_default ON)
else()
  set(_pd_mpi_default OFF)
endif()
option(PAVEDYN_USE_MPI "Build distributed fleet runs with MPI (OpenMPI). Default ON when MPI is found." ${_pd_mpi_default})
option(PAVEDYN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer. Default OFF." OFF)
option(PAVEDYN_WERROR "Treat compiler warnings as errors (CI turns this ON). Default OFF." OFF)
option(PAVEDYN_BUILD_TESTS "Build the ctest suite. Default ON." ON)
option(PAVEDYN_BUILD_BENCH "Build the benchmarks in bench/. Default ON." ON)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (default Release)" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# ---------------------------------------------------------------- dependencies (Debian packages)
find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
find_package(LAPACK REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CHOLMOD REQUIRED)
find_package(Random123 REQUIRED)
find_library(PD_LIBM m)
if(PAVEDYN_USE_OPENCL)
  find_package(OpenCL REQUIRED)
endif()
if(PAVEDYN_USE_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
endif()
if(PAVEDYN_USE_CUDA)
  enable_language(CUDA)
endif()

# ---------------------------------------------------------------- warnings and sanitizers
set(PD_WARN_FLAGS -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes)
if(PAVEDYN_WERROR)
  list(APPEND PD_WARN_FLAGS -Werror)
endif()
if(PAVEDYN_SANITIZE)
  # Debug + sanitizers compiles at -O1 (after CMake's -g, so it wins over the -O0 default): the usual
  # setting for sanitizer CI (the ASan documentation recommends -O1 or higher for reasonable speed);
  # with -fno-omit-frame-pointer the reports keep full stacks. batch_cli: 166 s at -O0, 24 CPU s at
  # -O1 (docs/validation.md "Test time"). clang's -O1 has no loop vectorizer, so every
  # `#pragma omp simd` loop would warn (-Wpass-failed, an error with -Werror): that warning is off there.
  add_compile_options($<$<COMPILE_LANGUAGE:C>:-fsanitize=address,undefined>
                      $<$<COMPILE_LANGUAGE:C>:-fno-sanitize-recover=all>
                      $<$<COMPILE_LANGUAGE:C>:-fno-omit-frame-pointer>
                      $<$<AND:$<COMPILE_LANGUAGE:C>,$<CONFIG:Debug>>:-O1>
                      $<$<AND:$<COMPILE_LANGUAGE:C>,$<CONFIG:Debug>,$<C_COMPILER_ID:Clang>>:-Wno-pass-failed>)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---------------------------------------------------------------- library
configure_file(include/pavedyn/version.h.in "${CMAKE_CURRENT_BINARY_DIR}/include/pavedyn/version.h" @ONLY)

file(GLOB_RECURSE PD_LIB_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/host/*.c")
list(FILTER PD_LIB_SOURCES EXCLUDE REGEX "/host/cli/")
add_library(pavedyn ${PD_LIB_SOURCES})
target_compile_options(pavedyn PRIVATE $<$<COMPILE_LANGUAGE:C>:${PD_WARN_FLAGS}>)
target_compile_definitions(pavedyn PRIVATE _POSIX_C_SOURCE=200809L)
target_include_directories(pavedyn
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
          $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/host/private
          ${CMAKE_CURRENT_SOURCE_DIR}/kernels
          ${CMAKE_CURRENT_BINARY_DIR}/kernels)
target_link_libraries(pavedyn
  PUBLIC  OpenMP::OpenMP_C
  PRIVATE PkgConfig::LAPACKE ${LAPACK_LIBRARIES} PkgConfig::FFTW3 PkgConfig::INIH
          HDF5::HDF5 SuiteSparse::CHOLMOD Random123::Random123 ${PD_LIBM})
set(PD_PC_EXTRA_LIBS "")
# pavedyn.pc's Libs: OpenMP is a PUBLIC dependency of the static library (its GOMP calls), so a
# consumer linking with pkg-config needs the OpenMP flag too (tests/install links one statically).
set(PD_PC_PUBLIC_LIBS "${OpenMP_C_FLAGS}")
if(PAVEDYN_SANITIZE)
  # A sanitized static library needs the sanitizer runtime in whatever links it.
  target_link_options(pavedyn INTERFACE -fsanitize=address,undefined)
  string(APPEND PD_PC_PUBLIC_LIBS " -fsanitize=address,undefined")
endif()
if(PAVEDYN_USE_OPENCL)
  target_link_libraries(pavedyn PRIVATE OpenCL::OpenCL)
  target_compile_definitions(pavedyn PUBLIC PAVEDYN_HAVE_OPENCL=1 CL_TARGET_OPENCL_VERSION=120)
  string(APPEND PD_PC_EXTRA_LIBS " -lOpenCL")
endif()

if(PAVEDYN_USE_CUDA)
  target_compile_definitions(pavedyn PUBLIC PAVEDYN_HAVE_CUDA=1)
endif()

# Module-specific build rules (kernel embedding, CUDA objects, ...) live next to
# the code they build: host/<module>/module.cmake; the kernel rules are cmake/kernels.cmake.
include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/kernels.cmake")
file(GLOB PD_MODULE_CMAKE CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/host/*/module.cmake")
foreach(_m IN LISTS PD_MODULE_CMAKE)
  include("${_m}")
endforeach()

# ---------------------------------------------------------------- command-line tool
include(gen_cli_table)
pd_generate_cli_table("${CMAKE_CURRENT_BINARY_DIR}/cli/pd_cli_commands.h")
file(GLOB PD_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/host/cli/*.c")
add_executable(pavedyn_cli ${PD_CLI_SOURCES})
set_target_properties(pavedyn_cli PROPERTIES OUTPUT_NAME pavedyn)
target_compile_options(pavedyn_cli PRIVATE ${PD_WARN_FLAGS})
target_compile_definitions(pavedyn_cli PRIVATE _POSIX_C_SOURCE=200809L)
# host/private for pd_bench.h only: the measurement hooks of `pavedyn bench` (DGEMM rate, the backends'
# Philox kernel), which are not part of the installed API; every other command uses the public headers.
target_include_directories(pavedyn_cli PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/cli" "${CMAKE_CURRENT_SOURCE_DIR}/host/cli"
                           "${CMAKE_CURRENT_SOURCE_DIR}/host/private")
target_link_libraries(pavedyn_cli PRIVATE pavedyn ${PD_LIBM})
if(PAVEDYN_USE_MPI)
  target_link_libraries(pavedyn_cli PRIVATE MPI::MPI_C)
  target_compile_definitions(pavedyn_cli PRIVATE PAVEDYN_HAVE_MPI=1)
endif()

# ---------------------------------------------------------------- tests, benchmarks
if(PAVEDYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PAVEDYN_BUILD_BENCH AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()

# ---------------------------------------------------------------- install + package export
install(TARGETS pavedyn EXPORT pavedynTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS pavedyn_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/pavedyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/include/pavedyn/version.h" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pavedyn)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pavedyn)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/pavedynConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/pavedynConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pavedyn)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/pavedynConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(EXPORT pavedynTargets NAMESPACE pavedyn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pavedyn)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/pavedynConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/pavedynConfigVersion.cmake"
              cmake/FindCHOLMOD.cmake cmake/FindRandom123.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pavedyn)
configure_file(cmake/pavedyn.pc.in "${CMAKE_CURRENT_BINARY_DIR}/pavedyn.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/pavedyn.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
