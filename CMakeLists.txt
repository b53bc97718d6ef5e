cmake_minimum_required(VERSION 3.20)

# deal.II must be found before project() so that it can set the compiler it was built with.
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

project(geohazard VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GEOHAZARD_NATIVE "Optimise for the build machine's processor (-march=native)" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(VTK REQUIRED COMPONENTS IOXML CommonCore CommonDataModel)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)

include(cmake/geohazard.cmake)

add_subdirectory(core)
add_subdirectory(materials)
add_subdirectory(sph)
add_subdirectory(meshes)
add_subdirectory(fem_init)
add_subdirectory(coupling)
add_subdirectory(pipelines)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
