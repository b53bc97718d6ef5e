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
  retention_keys.cc
  probes.cc
  soil.cc
  soil_initial_state.cc
  soil_law.cc
  soil_pore_flow.cc
  soil_unsaturated.cc
  soil_report.cc
  soil_pairs.cc
  sph_stage.cc
  runout.cc
  stability.cc
  transport.cc
  transport_flow.cc
  transport_report.cc
  transport_unsaturated.cc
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
# Eigen's sparse LU, instantiated with AVX-512, trips GCC 12's maybe-uninitialized analysis in
# its own packet code (avx512fintrin.h), not in this project's. Its dynamic-size instantiations
# are hidden: libgmsh carries its own, built with other flags, and an executable exports the
# weak symbols a shared library also defines, so gmsh would call ours (a heap corruption in
# gmsh's PartialPivLU<MatrixXd> when meshing).
set_source_files_properties(transport_flow.cc PROPERTIES COMPILE_OPTIONS
  "-Wno-maybe-uninitialized;-fvisibility=hidden;-fvisibility-inlines-hidden")
