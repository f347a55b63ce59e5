# A C++ program outside this project that uses only the control layer of the installed package.
# FCL and pkg-config (through which LCM is found) are disabled: configuring proves the control
# layer needs neither.
cmake_minimum_required(VERSION 3.20)
project(control_consumer CXX)
set(CMAKE_DISABLE_FIND_PACKAGE_fcl ON)
set(CMAKE_DISABLE_FIND_PACKAGE_PkgConfig ON)
find_package(pigeonlcm REQUIRED COMPONENTS control)
add_executable(control_consumer main.cpp)
target_link_libraries(control_consumer PRIVATE pigeonlcm::control)
