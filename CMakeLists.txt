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

# The default binary runs on any x86-64 processor with AVX2 and FMA (x86-64-v3, Haswell and
# later); GEOHAZARD_NATIVE=ON optimises for the build machine's processor instead. Either way the
# binary checks at start that the processor has the instructions it was built for.
option(GEOHAZARD_NATIVE "Optimise for the build machine's processor (-march=native)" OFF)
set(GEOHAZARD_ARCH "x86-64-v3" CACHE STRING "-march of a build without GEOHAZARD_NATIVE")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(VTK REQUIRED COMPONENTS IOXML CommonCore CommonDataModel CommonMisc)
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
