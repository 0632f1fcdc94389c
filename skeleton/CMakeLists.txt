# The skeleton library: pure C++ (+GLM), no Vulkan, no glTF.
file(GLOB SKELETON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vkskel_skeleton STATIC ${SKELETON_SOURCES})
target_include_directories(vkskel_skeleton PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(vkskel_skeleton PUBLIC glm::glm Threads::Threads)

# The benchmark (not a test): scripts/bench_skeleton.sh runs it.
add_executable(vkskel_bench_skeleton bench/bench_skeleton.cpp)
target_link_libraries(vkskel_bench_skeleton PRIVATE vkskel_skeleton)
