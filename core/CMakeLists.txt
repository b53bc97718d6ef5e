add_library(geohazard_core
  cpu_check.cc
  cpu_features.cc
  error.cc
  files.cc
  hash.cc
  hdf5_file.cc
  log.cc
  parameters.cc
  progress.cc
  time_series.cc
  vtk_writer.cc
)
geohazard_target_options(geohazard_core)
geohazard_use_dealii_privately(geohazard_core)
target_link_libraries(geohazard_core PRIVATE ${VTK_LIBRARIES} ${HDF5_C_LIBRARIES} OpenSSL::Crypto
                                     PUBLIC nlohmann_json::nlohmann_json)
target_include_directories(geohazard_core SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
vtk_module_autoinit(TARGETS geohazard_core MODULES ${VTK_LIBRARIES})
# The processor check runs before anything else and must run on any x86-64 processor.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(cpu_check.cc PROPERTIES COMPILE_OPTIONS "-march=x86-64;-mtune=generic")
endif()
