cmake_minimum_required(VERSION 3.25)
project(cargoslip VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# The DEM engine (src/dem: the contact and integration loops) is compiled for the build
# machine's CPU by default: on this project's machines (x86-64 with AVX-512) it is 10-20 % faster
# (results/benchmarks.md). Only the engine library: the rest, which shares Eigen types with the
# Ceres and HDF5 libraries built for generic x86-64, keeps the generic flags (Eigen's alignment
# must agree across that boundary). A build is bit-reproducible on its own; two builds with
# different flags agree only to rounding (FMA contraction). -DCARGOSLIP_NATIVE=OFF for a binary
# that runs on any x86-64 machine.
option(CARGOSLIP_NATIVE "Compile the DEM engine for the build machine's CPU (-march=native)" ON)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(GTest REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(benchmark QUIET)
find_package(Threads REQUIRED)

# Where the plotting scripts live (the CLI calls them with Debian's python3).
set(CARGOSLIP_SCRIPTS_DIR "${CMAKE_SOURCE_DIR}/scripts")
set(CARGOSLIP_SOURCE_DIR "${CMAKE_SOURCE_DIR}")

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

add_subdirectory(src)
add_subdirectory(calibration)

enable_testing()
include(GoogleTest)
add_subdirectory(tests)
