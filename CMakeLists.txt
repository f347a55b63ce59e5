cmake_minimum_required(VERSION 3.20)
project(pigeonlcm VERSION 0.1.0 LANGUAGES C CXX)

# The C++ core builds on its own (find_package(pigeonlcm) from other C++ code);
# the Python module and the C++ tests are optional layers on top of it.
option(PIGEON_BUILD_PYTHON "Build the pybind11 module pigeonlcm._core" OFF)
option(PIGEON_BUILD_TESTS "Build the C++ unit tests (ctest)" OFF)
option(PIGEON_BUILD_BENCHMARKS "Build the C++ benchmarks (reported, not asserted)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)

include(cmake/lcmtypes.cmake)
pigeon_generate_lcmtypes(PIGEON_LCM_CPP_DIR PIGEON_LCM_PYTHON_DIR)
# pigeon_msgs.jar for LCM's lcm-spy, when a JDK and lcm.jar are present (docs/spy.md)
include(cmake/lcmtypes_java.cmake)

file(GLOB PIGEON_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/*.cpp)
add_library(pigeon_core ${PIGEON_CORE_SOURCES})
add_library(pigeonlcm::pigeon_core ALIAS pigeon_core)
target_include_directories(pigeon_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<BUILD_INTERFACE:${PIGEON_LCM_CPP_DIR}>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(pigeon_core PUBLIC Eigen3::Eigen fcl PkgConfig::LCM)
target_compile_options(pigeon_core PRIVATE -Wall -Wextra)
# Debian's LCM 1.3 lcm_coretypes.h type-puns doubles through int64_t pointers; with strict aliasing
# GCC may reorder those accesses and decode garbage. Everything including the generated headers
# needs this, so it is public.
target_compile_options(pigeon_core PUBLIC -fno-strict-aliasing)
add_dependencies(pigeon_core pigeon_lcmtypes)

# The runtime's executables (vehicle node, plant node, logger); the wheel installs them into
# pigeonlcm/bin, a plain install into bin/.
add_subdirectory(cpp/apps)

if(PIGEON_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()

if(PIGEON_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(PIGEON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(cpp/tests)
endif()

if(NOT SKBUILD)
  include(cmake/install_package.cmake)
endif()

# The shipped scenarios: scenarios/ is their one copy in the repository; the wheel carries them as
# package data of pigeonlcm.scenario (read with importlib.resources, scenario/packaged.py).
if(SKBUILD)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/scenarios/ DESTINATION pigeonlcm/scenario/data
          FILES_MATCHING PATTERN "*.yaml")
endif()
