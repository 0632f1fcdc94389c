# One GoogleTest executable per test file:
#   unit/      host and shared-header tests, no Vulkan device (also run under ASan/UBSan)
#   skeleton/  the skeleton library (also run under ASan/UBSan)
#   gpu/       tests that need a Vulkan device (lavapipe in CI), validation layers on
find_package(GTest REQUIRED)
include(GoogleTest)

set(VKSKEL_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR})
set(VKSKEL_SAMPLES_DIR ${PROJECT_SOURCE_DIR}/../shared/gltf-samples)

function(vkskel_tests folder label)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    set(target ${folder}_${name})
    add_executable(${target} ${source})
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main Threads::Threads)
    target_compile_definitions(${target} PRIVATE
      VKSKEL_TEST_DATA="${VKSKEL_TEST_DATA}" VKSKEL_SAMPLES_DIR="${VKSKEL_SAMPLES_DIR}"
      VKSKEL_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes" VKSKEL_BINARY="$<TARGET_FILE:vkskel>")
    gtest_discover_tests(${target} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

# Statistical helpers (chi-square goodness of fit) for the sampling tests.
add_library(vkskel_test_stats STATIC stats/chi2.cpp)
target_include_directories(vkskel_test_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vkskel_test_stats PUBLIC glm::glm)

vkskel_tests(unit unit vkskel_scene vkskel_bvh vkskel_gpu_scene vkskel_output vkskel_cli vkskel_shared vkskel_test_stats
             vkskel_preview_view vkskel_guide)
vkskel_tests(skeleton unit vkskel_skeleton)
if(VKSKEL_GPU_TESTS)
  # Running vkskel as a user would, writing test scenes, comparing images by their variance.
  add_library(vkskel_test_support STATIC support/gltf_writer.cpp support/run_vkskel.cpp
                                         support/image_compare.cpp)
  target_include_directories(vkskel_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(vkskel_test_support PUBLIC vkskel_output vkskel_test_stats glm::glm)
  target_compile_definitions(vkskel_test_support PRIVATE VKSKEL_BINARY="$<TARGET_FILE:vkskel>")
  vkskel_tests(gpu gpu vkskel_host vkskel_test_support)
  file(GLOB gpu_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gpu/test_*.cpp)
  foreach(source ${gpu_tests})
    get_filename_component(name ${source} NAME_WE)
    add_dependencies(gpu_${name} vkskel)
  endforeach()
endif()

# The benchmark's traversal yardstick against Embree 3 (linked here only, never into vkskel).
find_package(embree 3 QUIET)
if(embree_FOUND AND VKSKEL_GPU_TESTS)
  add_executable(vkskel_bench bench/vkskel_bench.cpp)
  target_link_libraries(vkskel_bench PRIVATE vkskel_host embree Threads::Threads)
  set_target_properties(vkskel_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
