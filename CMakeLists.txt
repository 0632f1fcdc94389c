cmake_minimum_required(VERSION 3.25)
project(vkskel VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(VKSKEL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VKSKEL_GPU_TESTS "Build the tests that need a Vulkan device" ON)

add_compile_options(-Wall -Wextra)
if(VKSKEL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(glm REQUIRED)

add_subdirectory(skeleton)
add_subdirectory(shaders)
add_subdirectory(host)

enable_testing()
add_subdirectory(tests)
