cmake_minimum_required(VERSION 3.25)
project(sphFoam VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# CUDA is enabled whenever nvcc is found; SPHFOAM_CUDA=OFF forces a CPU-only build.
option(SPHFOAM_CUDA "Build the CUDA engine when a CUDA compiler is found" ON)
set(SPHFOAM_HAVE_CUDA OFF)
if(SPHFOAM_CUDA)
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES 90) # sm_90 machine code plus compute_90 PTX
    endif()
    enable_language(CUDA)
    # CMake 3.25 does not know nvcc's C++20 flag; the CUDA translation units are C++17 (the shared physics
    # headers use nothing newer), the host code C++20.
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    set(SPHFOAM_HAVE_CUDA ON)
  endif()
endif()
message(STATUS "sphFoam: CUDA engine ${SPHFOAM_HAVE_CUDA}")

find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# yaml-cpp 0.7 (Debian 12) exports "yaml-cpp", 0.8 exports "yaml-cpp::yaml-cpp".
if(TARGET yaml-cpp::yaml-cpp)
  set(SPHFOAM_YAML_TARGET yaml-cpp::yaml-cpp)
else()
  set(SPHFOAM_YAML_TARGET yaml-cpp)
endif()

# The commit goes into the solver banner.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE SPHFOAM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SPHFOAM_GIT_COMMIT AND DEFINED ENV{SPHFOAM_COMMIT})
  set(SPHFOAM_GIT_COMMIT $ENV{SPHFOAM_COMMIT}) # a copy of the tree without .git (the GPU machine)
endif()
if(NOT SPHFOAM_GIT_COMMIT)
  set(SPHFOAM_GIT_COMMIT unknown)
endif()

add_subdirectory(libsph)
add_subdirectory(applications)
add_subdirectory(utilities)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
