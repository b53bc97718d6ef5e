# Point-wise constitutive laws shared by the FEM and SPH stages: Eigen only.
add_library(geohazard_materials
  drucker_prager.cc
  elastic.cc
  mohr_coulomb.cc
  path_driver.cc
  pm4sand.cc
  pm4sand_integration.cc
  pm4sand_parameters.cc
  strength.cc
  retention.cc
)
geohazard_target_options(geohazard_materials)
target_link_libraries(geohazard_materials PUBLIC Eigen3::Eigen)
# GCC 12 reports false "may be used uninitialized" warnings inside its AVX-512 intrinsics when
# Eigen's dynamic-size LU is inlined with -march=native.
target_compile_options(geohazard_materials PRIVATE -Wno-maybe-uninitialized)
# The path driver's dynamic-size Eigen solves stay inside the executables: libgmsh defines the
# same instantiations, built with other flags, and an executable exports the weak symbols a
# shared library also defines (see sph/CMakeLists.txt on transport_flow.cc).
set_source_files_properties(path_driver.cc PROPERTIES COMPILE_OPTIONS
  "-fvisibility=hidden;-fvisibility-inlines-hidden")
