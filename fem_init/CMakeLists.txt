# FEM initialisation stage (deal.II, MPI): geostatic stress and its output.
add_library(geohazard_fem_init
  settings.cc
  geostatic.cc
  elastoplastic.cc
  strength_reduction.cc
  seepage.cc
  fem_output.cc
  fem_state.cc
  water_load.cc
  fem_stage.cc
)
geohazard_target_options(geohazard_fem_init)
geohazard_use_dealii_privately(geohazard_fem_init)
target_link_libraries(geohazard_fem_init PUBLIC geohazard_core geohazard_meshes geohazard_materials
                      OpenMP::OpenMP_CXX)
