set(GEOHAZARD_REVISION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/git_revision.cc)
add_custom_target(geohazard_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${GEOHAZARD_REVISION_SOURCE}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${GEOHAZARD_REVISION_SOURCE}
  COMMENT "git revision for run.json")

# The interpreter for the plotting scripts: the first candidate that has matplotlib.
set(GEOHAZARD_PYTHON "" CACHE STRING "python3 with matplotlib for the verification plots")
if(NOT GEOHAZARD_PYTHON)
  foreach(candidate python3 /usr/bin/python3)
    execute_process(COMMAND ${candidate} -c "import matplotlib, numpy"
                    RESULT_VARIABLE has_matplotlib OUTPUT_QUIET ERROR_QUIET)
    if(has_matplotlib EQUAL 0)
      set(GEOHAZARD_PYTHON ${candidate} CACHE STRING "" FORCE)
      break()
    endif()
  endforeach()
endif()
if(NOT GEOHAZARD_PYTHON)
  set(GEOHAZARD_PYTHON python3)
endif()

add_library(geohazard_pipelines
  scene.cc
  hand_off.cc
  paraview_state.cc
  plot_script.cc
  verify/verification.cc
  verify/case_runner.cc
  verify/coupled_column.cc
  verify/coupled_slope.cc
  verify/dam_break.cc
  verify/hydrostatic.cc
  verify/hydrostatic_ground.cc
  verify/terzaghi.cc
  verify/rainfall_column.cc
  verify/charny_sph.cc
  verify/ogata_banks.cc
  verify/henry.cc
  verify/convection_onset.cc
  verify/unsaturated_column.cc
  verify/point_source.cc
  verify/water_on_soil.cc
  verify/slide_into_water.cc
  verify/k0_column.cc
  verify/bui_collapse.cc
  verify/vertical_cut.cc
  verify/soil_incline.cc
  verify/base_shear.cc
  verify/column_collapse.cc
  element_test.cc
  data_dir.cc
  verify/geostatic.cc
  verify/slope_stability.cc
  verify/seepage_cases.cc
  ${GEOHAZARD_REVISION_SOURCE}
)
add_dependencies(geohazard_pipelines geohazard_git_revision)
geohazard_target_options(geohazard_pipelines)
target_compile_definitions(geohazard_pipelines PRIVATE
  GEOHAZARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GEOHAZARD_PYTHON="${GEOHAZARD_PYTHON}")
target_link_libraries(geohazard_pipelines PUBLIC geohazard_sph geohazard_fem_init geohazard_coupling geohazard_meshes
                                             geohazard_materials
                                             geohazard_core)

add_executable(geohazard main.cc)
geohazard_target_options(geohazard)
target_link_libraries(geohazard PRIVATE geohazard_pipelines CLI11::CLI11)
# The Henry reference's dense Eigen decompositions stay inside the executable (see the note on
# transport_flow.cc in sph/CMakeLists.txt: libgmsh defines the same instantiations).
set_source_files_properties(verify/henry.cc PROPERTIES COMPILE_OPTIONS
  "-fvisibility=hidden;-fvisibility-inlines-hidden")

# `cmake --install build [--prefix P]`: P/bin/geohazard with its example scenes, meshes, plotting
# scripts and docs under P/share/geohazard, where an installed binary looks for them
# (pipelines/data_dir.cc); the scenes keep their relative paths to the meshes.
include(GNUInstallDirs)
install(TARGETS geohazard RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(GEOHAZARD_SHARE ${CMAKE_INSTALL_DATADIR}/geohazard)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/pipelines/scenes DESTINATION ${GEOHAZARD_SHARE}/pipelines)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/meshes/sites ${PROJECT_SOURCE_DIR}/meshes/verification
        DESTINATION ${GEOHAZARD_SHARE}/meshes)
install(FILES ${PROJECT_SOURCE_DIR}/scripts/plot_run.py
              ${PROJECT_SOURCE_DIR}/scripts/plot_verification.py
              ${PROJECT_SOURCE_DIR}/scripts/plot_element_test.py
        DESTINATION ${GEOHAZARD_SHARE}/scripts)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs DESTINATION ${GEOHAZARD_SHARE})
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${GEOHAZARD_SHARE})
