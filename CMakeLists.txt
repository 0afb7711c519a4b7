cmake_minimum_required(VERSION 3.25)
project(ambra VERSION 0.1.0 DESCRIPTION "Robustness analysis of active magnetic bearing systems"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# One code model for the library, the program, the tests and the benchmarks, so that they can
# share a precompiled header.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(AMBRA_BUILD_TESTS "Build the test suite" ON)
option(AMBRA_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(AMBRA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AMBRA_UNITY_BUILD "Compile the sources in batches of several files per translation unit" ON)

# Most of a translation unit's compile time is spent instantiating the same Eigen, JSON and gtest
# templates again (a precompiled header saves the parsing, not that), so the full build compiles
# batches of AMBRA_UNITY_BATCH_SIZE files of one target together: about 40 % less compile time
# (docs/benchmarks.md, "CI budget"). The sources are written for it (no file-local name is
# defined twice in a layer); turn it off for quicker rebuilds of single files while developing.
if(AMBRA_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(AMBRA_UNITY_BATCH_SIZE 8 CACHE STRING "Source files per unity translation unit")
  set(CMAKE_UNITY_BUILD_BATCH_SIZE ${AMBRA_UNITY_BATCH_SIZE})
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus 3 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2 REQUIRED)
# Boost.Math for adaptive quadrature (header-only, used inside src/ only).
find_package(Boost 1.74 REQUIRED)
# DSDP 5.8 (libdsdp-dev) solves the LMIs of the structured singular value; Debian ships no CMake
# config for it, so header and library are located directly.
find_path(DSDP_INCLUDE_DIR dsdp5.h PATH_SUFFIXES dsdp REQUIRED)
find_library(DSDP_LIBRARY dsdp REQUIRED)
# SLICOT 5.0 (libslicot-dev) for H-infinity synthesis (SB10FD) and balanced truncation (AB09MD);
# a Fortran library without headers or CMake config: ambra declares the routines it calls.
find_library(SLICOT_LIBRARY slicot REQUIRED)
# LAPACK (liblapack-dev; OpenBLAS's, blocked, from libopenblas-serial-dev when installed) for
# the eigenvalues of large dense matrices and pencils (numerics/dense_eigenvalues.hpp).
find_package(LAPACK REQUIRED)
# Spectra (libspectra-dev, header-only, on Eigen): shift-and-invert Arnoldi for the poles of the
# full finite-element rotor on its supports (analysis/supported_rotor.hpp).
find_package(Spectra 1.0 REQUIRED)
# NLopt (libnlopt-cxx-dev): derivative-free search for the structured (modal) controller tuning.
find_package(NLopt 2.7 REQUIRED)

# Warnings as errors on our own targets only; third-party headers are included as SYSTEM.
add_library(ambra_warnings INTERFACE)
target_compile_options(ambra_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                -Wno-sign-conversion -Werror)
# GCC 12's -O3 middle end reports bogus out-of-bounds copies inside std::string (inlined
# char_traits::copy of string literals into a vector or a JSON value): GCC bugs of that release,
# fixed in GCC 13. They stay visible as warnings, they just cannot fail the build; every other
# warning still does.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(ambra_warnings INTERFACE -Wno-error=array-bounds
                                                  -Wno-error=stringop-overflow
                                                  -Wno-error=stringop-overread)
endif()
if(AMBRA_SANITIZE)
  target_compile_options(ambra_warnings INTERFACE -O1 -fsanitize=address,undefined
                                                  -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(ambra_warnings INTERFACE -fsanitize=address,undefined)
endif()
option(AMBRA_LIBFUZZER "Build the libFuzzer target ambra_reader_fuzz (clang)" OFF)
if(AMBRA_LIBFUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AMBRA_LIBFUZZER needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # The library's edges are what libFuzzer's coverage guidance sees: without this only the
  # target's own file is instrumented and the fuzzer mutates blindly.
  target_compile_options(ambra_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()

# The headers nearly every translation unit parses, compiled once per target family (library,
# program, tests): Eigen with ambra's explicit instantiations of its decompositions
# (numerics/eigen_instantiations.hpp), nlohmann-json and toml++. A build without precompiled
# headers (CMAKE_DISABLE_PRECOMPILE_HEADERS) gives the same program, only more slowly.
set(AMBRA_PRECOMPILED_HEADERS <complex> <string> <vector> <Eigen/Dense> <nlohmann/json.hpp>
                              <toml++/toml.h>
                              "${PROJECT_SOURCE_DIR}/include/ambra/numerics/eigen_instantiations.hpp")

add_subdirectory(src)
add_subdirectory(apps)

if(AMBRA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AMBRA_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Installed package: find_package(ambra) gives ambra::ambra.
install(DIRECTORY include/ambra DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ambra EXPORT ambraTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ambra_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT ambraTargets NAMESPACE ambra:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ambra)
configure_package_config_file(cmake/ambraConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/ambraConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ambra)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ambraConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ambraConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/ambraConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ambra)
