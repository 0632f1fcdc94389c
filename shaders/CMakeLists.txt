# Compiles every kernel to SPIR-V at build time and embeds it in the library
# vkskel_shaders; a GLSL error fails the build.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

file(GLOB KERNELS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.comp)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${GEN_DIR})

set(SPV_HEADERS)
set(REGISTRY_INCLUDES "")
set(REGISTRY_ENTRIES "")
foreach(kernel ${KERNELS})
  get_filename_component(name ${kernel} NAME_WE)
  set(header ${GEN_DIR}/${name}.spv.h)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${GLSLANG_VALIDATOR} --target-env vulkan1.2 -g0 --quiet
            -I${CMAKE_CURRENT_SOURCE_DIR} --vn spv_${name}
            --depfile ${header}.d -o ${header} ${kernel}
    DEPENDS ${kernel}
    DEPFILE ${header}.d
    COMMENT "GLSL ${name}.comp"
    VERBATIM)
  list(APPEND SPV_HEADERS ${header})
  string(APPEND REGISTRY_INCLUDES "#include \"${name}.spv.h\"\n")
  string(APPEND REGISTRY_ENTRIES "    {\"${name}\", {spv_${name}, std::size(spv_${name})}},\n")
endforeach()

configure_file(${CMAKE_CURRENT_SOURCE_DIR}/registry.cpp.in ${GEN_DIR}/registry.cpp @ONLY)
add_library(vkskel_shaders STATIC ${GEN_DIR}/registry.cpp ${SPV_HEADERS})
target_include_directories(vkskel_shaders PRIVATE ${GEN_DIR}
                           PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(vkskel_shaders PUBLIC glm::glm)

# The shared headers alone, for CPU code that runs what the GPU runs.
add_library(vkskel_shared INTERFACE)
target_include_directories(vkskel_shared INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vkskel_shared INTERFACE glm::glm)
