# Coupling stage: SPH particles seeded in the FEM state's cells, fields mapped onto them.
add_library(geohazard_coupling
  seeding.cc
  coupling_stage.cc
  at_rest.cc
)
geohazard_target_options(geohazard_coupling)
target_link_libraries(geohazard_coupling PUBLIC geohazard_core geohazard_fem_init geohazard_sph Eigen3::Eigen)
