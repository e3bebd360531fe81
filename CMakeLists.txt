cmake_minimum_required(VERSION 3.22)
project(calib VERSION 0.1.0 LANGUAGES CXX)

# One project; every folder below is a library target or an executable (docs/design.md).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CALIB_NATIVE "Tune for the build machine (-march=native); the hex kernel is vectorised across elements" ON)
option(CALIB_BUILD_TESTS "Build the Catch2 test suite and benchmarks" ON)
option(CALIB_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(CALIB_MPI "Spread the simulations of calib fit over MPI ranks (OpenMPI from Debian; calib/fit/mpi_pool.hpp)" OFF)
option(CALIB_PCH "Precompile the heaviest third-party headers (CLI11, Ceres, Catch2, Eigen) once per room" ON)
option(CALIB_UNITY "Compile the sources of each target in batches of 8 (CMake unity build); calib/fe and calib/fe/static are always compiled file by file" ON)
option(CALIB_FUZZ "Build the libFuzzer targets of tests/fuzz (Clang only; use with CALIB_SANITIZE)" OFF)

# A unity build compiles the headers (Eigen, Ceres, nlohmann::json, CLI11, Catch2) a target's
# files share once per batch instead of once per file: it halves the build's CPU time
# (docs/testing.md). Every file still stands alone (no file relies on a batch-mate's includes:
# the CALIB_UNITY=OFF build checks it), and names at file scope are unique within a target.
if(CALIB_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # Debian 12's GCC 12 raises two known false positives inside its own headers, not in ours:
  # -Wmaybe-uninitialized on _mm512_undefined_* in avx512fintrin.h when Eigen vectorises
  # with AVX-512 (GCC PR 105593), and -Wrestrict in char_traits.h for std::string
  # concatenation (GCC PR 105329). Both are fixed in GCC 13.
  add_compile_options(-Wno-maybe-uninitialized -Wno-restrict)
endif()
if(CALIB_NATIVE)
  add_compile_options(-march=native)
endif()
if(CALIB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies: Debian 12 packages only, nothing vendored or downloaded (scripts/calib-run installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(NLopt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED)
find_package(SUNDIALS 6 REQUIRED COMPONENTS kinsol cvode nvecserial)
find_package(Catch2 2 REQUIRED)

enable_testing()

# Dependency direction, one way only:
#   models <- calib/fe <- specimens <- calib/fit <- calib/cli ;  calib/io is used by fit and cli.
add_subdirectory(models)
# calib/fe/static is the static-equilibrium path (KINSOL + sparse Cholesky) on top of the explicit
# engine, in its own target so that the explicit engine needs neither SUNDIALS nor CHOLMOD.
add_subdirectory(calib/io)
add_subdirectory(calib/fe)
add_subdirectory(calib/fe/static)
add_subdirectory(specimens)
add_subdirectory(validation)
add_subdirectory(synthetic)
add_subdirectory(decks)
add_subdirectory(calib/fit)
add_subdirectory(calib/cli)
if(CALIB_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(CALIB_FUZZ)
  # libFuzzer ships with Clang only (Debian: clang + libclang-rt-14-dev).
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CALIB_FUZZ needs Clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_subdirectory(tests/fuzz)
endif()
