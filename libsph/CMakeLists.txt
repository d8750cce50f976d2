file(GLOB_RECURSE SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SPHFOAM_HAVE_CUDA)
  file(GLOB_RECURSE SPH_CUDA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engines/cuda/*.cu)
  list(APPEND SPH_SOURCES ${SPH_CUDA_SOURCES})
else()
  # Without nvcc the CUDA engine is replaced by a factory that reports "not built".
  list(FILTER SPH_SOURCES EXCLUDE REGEX "engines/cuda/.*")
endif()

# libsph/parallel needs MPI: it is its own library (below), so the other tools never link MPI.
list(FILTER SPH_SOURCES EXCLUDE REGEX "/parallel/.*")

add_library(sph SHARED ${SPH_SOURCES})
target_include_directories(sph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sph PUBLIC ${SPHFOAM_YAML_TARGET} fmt::fmt OpenMP::OpenMP_CXX)
target_compile_definitions(sph PUBLIC SPHFOAM_VERSION="${PROJECT_VERSION}"
                                      SPHFOAM_GIT_COMMIT="${SPHFOAM_GIT_COMMIT}")
target_compile_options(sph PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>)
if(SPHFOAM_HAVE_CUDA)
  find_package(CUDAToolkit REQUIRED)
  target_compile_definitions(sph PUBLIC SPHFOAM_HAVE_CUDA=1)
  target_link_libraries(sph PRIVATE CUDA::cudart)
  target_compile_options(sph PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -lineinfo
                                     -Xcompiler=-fopenmp --use_fast_math>)
  set_target_properties(sph PROPERTIES CUDA_SEPARABLE_COMPILATION OFF)
endif()

if(SPHFOAM_HAVE_MPI)
  file(GLOB SPH_PARALLEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/parallel/*.cpp)
  add_library(sphParallel SHARED ${SPH_PARALLEL_SOURCES})
  target_link_libraries(sphParallel PUBLIC sph MPI::MPI_CXX)
  target_compile_definitions(sphParallel PUBLIC SPHFOAM_HAVE_MPI=1)
  target_compile_options(sphParallel PRIVATE -Wall -Wextra)
endif()
