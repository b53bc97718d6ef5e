# Project-wide compile settings for a geohazard target.
function(geohazard_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local)
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${target} PRIVATE -O3)
    if(GEOHAZARD_NATIVE)
      target_compile_options(${target} PRIVATE -march=native)
    else()
      target_compile_options(${target} PRIVATE -march=${GEOHAZARD_ARCH})
    endif()
  endif()
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

# Gives a target deal.II's headers and library without exporting deal.II's compile flags to the
# targets that link it: SPH code links core but must compile without deal.II's headers and flags.
function(geohazard_use_dealii_privately target)
  if(NOT DEAL_II_TARGET_CONFIG_INCLUDED)
    include(${DEAL_II_TARGET_CONFIG})
    set(DEAL_II_TARGET_CONFIG_INCLUDED TRUE PARENT_SCOPE)
  endif()
  target_include_directories(${target} SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
  target_compile_definitions(${target} PRIVATE ${DEAL_II_USER_DEFINITIONS}
                                               ${DEAL_II_USER_DEFINITIONS_RELEASE})
  target_link_libraries(${target} PRIVATE ${DEAL_II_TARGET_RELEASE})
endfunction()
