cmake_minimum_required(VERSION 3.25)
project(ambra VERSION 0.1.0 DESCRIPTION "Robustness analysis of active magnetic bearing systems"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(AMBRA_BUILD_TESTS "Build the test suite" ON)
option(AMBRA_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(AMBRA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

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
# NLopt (libnlopt-cxx-dev): derivative-free search for the structured (modal) controller tuning.
find_package(NLopt 2.7 REQUIRED)

# Warnings as errors on our own targets only; third-party headers are included as SYSTEM.
add_library(ambra_warnings INTERFACE)
target_compile_options(ambra_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                -Wno-sign-conversion -Werror)
if(AMBRA_SANITIZE)
  target_compile_options(ambra_warnings INTERFACE -O1 -fsanitize=address,undefined
                                                  -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(ambra_warnings INTERFACE -fsanitize=address,undefined)
endif()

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
