find_package(GTest REQUIRED)
include(GoogleTest)

# Fast unit tests: every tests/unit/*.cpp in one binary.
file(GLOB UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
# test_snapshots*.cpp test the snapshots library, which exists only where libpng was found.
if(NOT TARGET sphSnapshots)
  list(FILTER UNIT_TESTS EXCLUDE REGEX "/test_snapshots[^/]*\\.cpp$")
endif()
add_executable(sphUnitTests ${UNIT_TESTS})
target_link_libraries(sphUnitTests PRIVATE sph GTest::gtest GTest::gtest_main)
if(TARGET sphSnapshots)
  target_link_libraries(sphUnitTests PRIVATE sphSnapshots)
endif()
target_compile_definitions(sphUnitTests PRIVATE SPHFOAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                SPHFOAM_BINARY_DIR="${CMAKE_BINARY_DIR}")
gtest_discover_tests(sphUnitTests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Heavier tests (label long): run by ctest by default, excluded with -LE long.
file(GLOB LONG_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/long/*.cpp)
if(LONG_TESTS)
  add_executable(sphLongTests ${LONG_TESTS})
  target_link_libraries(sphLongTests PRIVATE sph GTest::gtest GTest::gtest_main)
  target_compile_definitions(sphLongTests PRIVATE SPHFOAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                  SPHFOAM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(sphLongTests PROPERTIES LABELS long DISCOVERY_TIMEOUT 60)
endif()

# GPU tests (label gpu): built always, each skips with a printed reason where no CUDA device is usable.
file(GLOB GPU_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gpu/*.cpp)
if(GPU_TESTS)
  add_executable(sphGpuTests ${GPU_TESTS})
  target_link_libraries(sphGpuTests PRIVATE sph GTest::gtest GTest::gtest_main)
  target_compile_definitions(sphGpuTests PRIVATE SPHFOAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                 SPHFOAM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(sphGpuTests PROPERTIES LABELS gpu DISCOVERY_TIMEOUT 60)
endif()

# MPI tests (label mpi): decomposed runs under mpirun, where sphFoam -parallel is built (tests/mpi).
if(TARGET sphParallel)
  add_subdirectory(mpi)
endif()

# Script tests (end to end, VTK read-back): tests/e2e/*.sh, each run with the source and build dirs.
# They build nothing: helpers such as writeVtkSample are ordinary targets of the normal build. Exit code 77
# means a prerequisite (e.g. python3-vtk9) is missing and is reported as skipped.
add_executable(writeVtkSample tools/writeVtkSample.cpp)
target_link_libraries(writeVtkSample PRIVATE sph)
file(GLOB E2E_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.sh)
foreach(t ${E2E_TESTS})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME e2e.${name} COMMAND bash ${t} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(e2e.${name} PROPERTIES LABELS "e2e" TIMEOUT 900 SKIP_RETURN_CODE 77)
endforeach()
