# Benchmark harness: nothing here builds by default. The targets run bench/run_benchmarks.py
# on this build's geohazard and write docs/performance.md and bench/results.csv:
#   cmake --build <build dir> --target benchmark        # the full benchmark (~15 min, idle machine)
#   cmake --build <build dir> --target benchmark-quick  # 300 steps at dp 0.01 m: tests the harness
foreach(kind benchmark benchmark-quick)
  set(extra)
  if(kind STREQUAL "benchmark-quick")
    set(extra --quick)
  endif()
  add_custom_target(${kind}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_benchmarks.py --binary $<TARGET_FILE:geohazard> ${extra}
    DEPENDS geohazard
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    USES_TERMINAL
    COMMENT "CaseDambreakVal2D benchmark (bench/run_benchmarks.py ${extra})")
endforeach()
# The SPH soil module on the Bui et al. (2008) collapse at about 40k and 160k particles, against
# water at the same counts (bench/run_soil_benchmarks.py; a few minutes on an idle machine):
#   cmake --build <build dir> --target benchmark-soil
add_custom_target(benchmark-soil
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_soil_benchmarks.py --binary $<TARGET_FILE:geohazard>
  DEPENDS geohazard
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "Bui collapse soil benchmark against water (bench/run_soil_benchmarks.py)")
# The FEM stage on the dumpsite section at about 2e4-8e5 DoFs, 1 and 2 MPI ranks
# (bench/run_fem_benchmark.py; about 2 minutes):
#   cmake --build <build dir> --target benchmark-fem
add_custom_target(benchmark-fem
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fem_benchmark.py --binary $<TARGET_FILE:geohazard>
  DEPENDS geohazard
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "FEM benchmark on the dumpsite section (bench/run_fem_benchmark.py)")
# The coupling stage seeding and mapping about 1e6 particles from about 1e5 cells of the dumpsite
# section, on 1 and 2 threads (bench/run_seeding_benchmark.py; about 3 minutes):
#   cmake --build <build dir> --target benchmark-seeding
add_custom_target(benchmark-seeding
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_seeding_benchmark.py --binary $<TARGET_FILE:geohazard>
  DEPENDS geohazard
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "Coupling seeding benchmark on the dumpsite section (bench/run_seeding_benchmark.py)")
# Flow and solute transport on the Henry problem at about 40k particles against water at the same
# count, on 1 and 2 threads (bench/run_transport_benchmark.py; a few minutes):
#   cmake --build <build dir> --target benchmark-transport
add_custom_target(benchmark-transport
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_transport_benchmark.py --binary $<TARGET_FILE:geohazard>
  DEPENDS geohazard
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "Henry transport benchmark against water (bench/run_transport_benchmark.py)")
