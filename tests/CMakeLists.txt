include(GoogleTest)

# Unit tests: one executable from every tests/unit/*.cc, seconds each.
file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cc)
add_executable(geohazard_unit_tests ${unit_sources})
geohazard_target_options(geohazard_unit_tests)
target_link_libraries(geohazard_unit_tests PRIVATE geohazard_pipelines GTest::gtest_main)
# io_test reads the written .vtp files back with VTK's own reader.
target_link_libraries(geohazard_unit_tests PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS geohazard_unit_tests MODULES ${VTK_LIBRARIES})
if(GEOHAZARD_NATIVE)
  set(build_arch native)
else()
  set(build_arch ${GEOHAZARD_ARCH})
endif()
target_compile_definitions(geohazard_unit_tests PRIVATE
  GEOHAZARD_BINARY="$<TARGET_FILE:geohazard>"
  GEOHAZARD_BUILD_DIR="${CMAKE_BINARY_DIR}"
  GEOHAZARD_BUILD_ARCH="${build_arch}"
  GEOHAZARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GEOHAZARD_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(geohazard_unit_tests geohazard)
gtest_discover_tests(geohazard_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Verification tests: closed forms and experiments at the coarsest level, labelled.
file(GLOB verification_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verification/*.cc)
add_executable(geohazard_verification_tests ${verification_sources})
geohazard_target_options(geohazard_verification_tests)
target_link_libraries(geohazard_verification_tests PRIVATE geohazard_pipelines GTest::gtest_main)
target_compile_definitions(geohazard_verification_tests PRIVATE
  GEOHAZARD_BINARY="$<TARGET_FILE:geohazard>"
  GEOHAZARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(geohazard_verification_tests PROPERTIES LABELS verification
                     DISCOVERY_TIMEOUT 60)

# Long: every verification case at three resolutions (several minutes; not part of the CI set).
add_test(NAME verify_all_three_levels
         COMMAND geohazard verify all --levels 3 --no-plots
                 --output ${CMAKE_BINARY_DIR}/verification-long)
set_tests_properties(verify_all_three_levels PROPERTIES LABELS long TIMEOUT 3600)
