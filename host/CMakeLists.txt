# host/: one small library per concept, so a test links only what it exercises.
find_package(Vulkan REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

function(vkskel_module name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(${name} PUBLIC vkskel_shared glm::glm)
endfunction()

# Scene loading (tinygltf) -> vkskel::Scene.
vkskel_module(vkskel_scene scene_gltf.cpp gltf_accessor.cpp gltf_images.cpp gltf_numbers.cpp
              gltf_materials.cpp gltf_textures.cpp scene_tangents.cpp scene.cpp)
target_link_libraries(vkskel_scene PRIVATE TinyGLTF::TinyGLTF stb nlohmann_json::nlohmann_json)

# Binned-SAH BVH and its CPU traversal.
vkskel_module(vkskel_bvh bvh.cpp bvh_sah.cpp)

# The `vkskel skeleton` subcommand: scene -> skeleton exports.
vkskel_module(vkskel_skeleton_command skeleton_command.cpp)
target_link_libraries(vkskel_skeleton_command PUBLIC vkskel_scene vkskel_skeleton vkskel_output
                                                     vkskel_guide)

# Skeleton guidance: the skeleton, the guided lights and their importance points (pure CPU).
vkskel_module(vkskel_guide guide.cpp)
target_link_libraries(vkskel_guide PUBLIC vkskel_bvh vkskel_skeleton)

# The scene as the kernels read it (pure CPU).
vkskel_module(vkskel_gpu_scene gpu_scene.cpp)
target_link_libraries(vkskel_gpu_scene PUBLIC vkskel_bvh)

# Image and statistics output.
vkskel_module(vkskel_output output_exr.cpp output_png.cpp atomic_file.cpp stats.cpp progress.cpp)
target_include_directories(vkskel_output PRIVATE /usr/include/stb)
target_link_libraries(vkskel_output PRIVATE OpenEXR::OpenEXR nlohmann_json::nlohmann_json)

# The command line (CLI11): argv -> Options / SkeletonCommandOptions.
vkskel_module(vkskel_cli cli.cpp)
target_link_libraries(vkskel_cli PRIVATE CLI11::CLI11)
target_compile_definitions(vkskel_cli PRIVATE VKSKEL_VERSION="${PROJECT_VERSION}")

# Vulkan: device, memory, pipelines, the wavefront renderer.
vkskel_module(vkskel_vulkan device.cpp buffer.cpp pipeline.cpp upload.cpp wavefront.cpp kernel_timer.cpp film.cpp
              bvh_trace.cpp)
target_link_libraries(vkskel_vulkan PUBLIC Vulkan::Vulkan vkskel_shaders vkskel_scene vkskel_bvh
                                           vkskel_gpu_scene vkskel_guide)

# A whole headless render: scene -> BVH -> device -> wavefront -> image and stats.
vkskel_module(vkskel_render render.cpp)
target_link_libraries(vkskel_render PUBLIC vkskel_vulkan vkskel_output vkskel_scene vkskel_bvh vkskel_cli)

# The preview's camera controller, progressive schedule and skeleton overlay (pure CPU,
# unit-tested).
vkskel_module(vkskel_preview_view preview_camera.cpp preview_refine.cpp preview_overlay.cpp)

# The windowed preview (--preview): GLFW window, swapchain, tone-map kernel, text.
find_package(glfw3 REQUIRED)
vkskel_module(vkskel_preview preview.cpp preview_frame.cpp preview_swapchain.cpp preview_text.cpp
              preview_window.cpp)
target_link_libraries(vkskel_preview PUBLIC vkskel_preview_view vkskel_render vkskel_vulkan
                                            Vulkan::Vulkan PRIVATE glfw)

# Everything in host/ but main.cpp.
add_library(vkskel_host INTERFACE)
target_link_libraries(vkskel_host INTERFACE vkskel_scene vkskel_bvh vkskel_output vkskel_vulkan
                                            vkskel_skeleton vkskel_skeleton_command vkskel_render
                                            vkskel_preview)

add_executable(vkskel main.cpp)
target_link_libraries(vkskel PRIVATE vkskel_host vkskel_cli Threads::Threads)
set_target_properties(vkskel PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(vkskel PRIVATE VKSKEL_VERSION="${PROJECT_VERSION}")
