cmake_minimum_required(VERSION 3.25)
project(granflow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(GRANFLOW_NATIVE "Optimise for this machine's CPU (-march=native)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(GRANFLOW_NATIVE)
  add_compile_options(-march=native)
endif()

# Every dependency is a Debian package; scripts/dependencies.sh installs them.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(Ceres 2 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# The version recorded in every output's provenance.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE GRANFLOW_GIT_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT GRANFLOW_GIT_VERSION)
  set(GRANFLOW_GIT_VERSION "unknown")
endif()
set(GRANFLOW_VERSION_STRING "${PROJECT_VERSION}+${GRANFLOW_GIT_VERSION}")

add_subdirectory(io)
add_subdirectory(dem)
add_subdirectory(fitting)
add_subdirectory(continuum)
add_subdirectory(cli)

enable_testing()
include(GoogleTest)
add_subdirectory(tests)
add_subdirectory(bench)
