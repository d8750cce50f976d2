# MPI tests (label mpi), built where libsph/parallel is (SPHFOAM_HAVE_MPI): the decomposition run on 2 and 3
# CPU ranks with mpirun --oversubscribe (a 2-core CI machine runs 3 ranks), and sphFoam -parallel end to end.
# mpirun refuses to run as root (CI does) unless told; the two variables are Open MPI's way to allow it.
# A rank waiting in a collective polls: with yield_when_idle it yields its core to the rank being waited for
# (Open MPI turns it on only when there are more ranks than cores; -np 2 on 2 busy cores took 50 s without).
file(GLOB MPI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sphMpiTests ${MPI_TESTS})
target_link_libraries(sphMpiTests PRIVATE sphParallel GTest::gtest)
target_compile_definitions(sphMpiTests PRIVATE SPHFOAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                               SPHFOAM_BINARY_DIR="${CMAKE_BINARY_DIR}")
set(SPHFOAM_MPI_TEST_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_yield_when_idle=1
                         OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE)
foreach(np 2 3)
  add_test(NAME mpi.decomposition.np${np}
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${np} $<TARGET_FILE:sphMpiTests>)
  set_tests_properties(mpi.decomposition.np${np} PROPERTIES LABELS mpi TIMEOUT 600 PROCESSORS ${np}
                       ENVIRONMENT "${SPHFOAM_MPI_TEST_ENV}")
endforeach()
add_test(NAME mpi.sphFoamParallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/parallel_restart.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}
                 ${MPIEXEC_EXECUTABLE})
set_tests_properties(mpi.sphFoamParallel PROPERTIES LABELS mpi TIMEOUT 900 PROCESSORS 3
                     ENVIRONMENT "${SPHFOAM_MPI_TEST_ENV}")
