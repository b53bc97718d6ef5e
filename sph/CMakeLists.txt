add_library(geohazard_sph
  bodies.cc
  cell_grid.cc
  checkpoint.cc
  geometry.cc
  interaction_water_soil.cc
  interactions.cc
  modules.cc
  neighbour_list.cc
  particles.cc
  polyline.cc
  probes.cc
  soil.cc
  soil_initial_state.cc
  soil_pore_flow.cc
  soil_unsaturated.cc
  soil_report.cc
  soil_pairs.cc
  sph_stage.cc
  runout.cc
  stability.cc
  transport.cc
  wall_boxes.cc
  wall_guard.cc
  water.cc
)
geohazard_target_options(geohazard_sph)
target_link_libraries(geohazard_sph PUBLIC geohazard_core geohazard_materials OpenMP::OpenMP_CXX Eigen3::Eigen)
# The pair loops vectorise (omp simd) only when sqrt sets no errno and floating-point operations
# may be evaluated speculatively (no trapping math): both change no result, since the code
# neither reads errno nor enables floating-point traps.
target_compile_options(geohazard_sph PRIVATE -fno-math-errno -fno-trapping-math)
