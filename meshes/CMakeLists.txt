# Site meshes: gmsh .geo/.msh reading with named physical groups, and their deal.II triangulation;
# survey profile CSV -> .geo -> .msh (geohazard mesh).
add_library(geohazard_meshes
  gmsh_reader.cc
  profile.cc
  profile_mesh.cc
  site_mesh.cc
)
geohazard_target_options(geohazard_meshes)
geohazard_use_dealii_privately(geohazard_meshes)
target_link_libraries(geohazard_meshes PUBLIC geohazard_core PRIVATE gmsh)
