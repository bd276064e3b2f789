cmake_minimum_required(VERSION 3.22)
project(dcada VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DCADA_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(DCADA_NATIVE "Compile for the host CPU (-march=native)" ON)
set(DCADA_SANITIZE "" CACHE STRING "Sanitizers to enable: '', 'address,undefined' or 'thread'")
option(DCADA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DCADA_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

include(cmake/warnings.cmake)
include(cmake/embed.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL 3 REQUIRED)

# one interface target that every dcada target links: warnings, sanitizers, cpu flags
add_library(dcada_options INTERFACE)
add_library(dcada::options ALIAS dcada_options)
dcada_set_warnings(dcada_options)
if(DCADA_NATIVE)
  target_compile_options(dcada_options INTERFACE -march=native)
endif()
if(DCADA_SANITIZE)
  # -fno-sanitize-recover=all: a UBSan finding aborts the test instead of only printing
  target_compile_options(dcada_options INTERFACE -fsanitize=${DCADA_SANITIZE}
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(dcada_options INTERFACE -fsanitize=${DCADA_SANITIZE}
                      -fno-sanitize-recover=all)
endif()
target_compile_definitions(dcada_options INTERFACE EIGEN_MPL2_ONLY)

# the DDS types (idlc)
add_subdirectory(idl)
add_subdirectory(common)
# the three state machines of the distributed runtime (libraries) and their DDS executables
add_subdirectory(sim_server)
add_subdirectory(robot_agent)
add_subdirectory(coordinator)

if(DCADA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
