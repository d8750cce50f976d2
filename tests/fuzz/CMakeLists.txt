# libFuzzer targets for the dictionary readers and the restart-file reader (docs/RELIABILITY.md), built only
# with -DSPHFOAM_FUZZ=ON and clang++ (libFuzzer is part of clang's compiler-rt; Debian: clang libclang-rt-14-dev):
#   cmake -S . -B build-fuzz -DSPHFOAM_CUDA=OFF -DSPHFOAM_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ -DBUILD_TESTING=OFF
#   cmake --build build-fuzz --target fuzzDictionary fuzzStateFile
#   bash tests/fuzz/run_fuzzers.sh build-fuzz 60
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SPHFOAM_FUZZ=ON needs clang++ for libFuzzer (found ${CMAKE_CXX_COMPILER_ID}); configure "
                      "a separate build directory with -DCMAKE_CXX_COMPILER=clang++")
endif()

# The readers under test are compiled again here with coverage instrumentation and the sanitizers, apart from
# the sph library (which needs OpenMP and everything else): libsph/case/*.cpp, the probesDict reader and the
# state file.
file(GLOB FUZZ_READER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/libsph/case/*.cpp)
list(APPEND FUZZ_READER_SOURCES ${CMAKE_SOURCE_DIR}/libsph/post/ProbesSettings.cpp
     ${CMAKE_SOURCE_DIR}/libsph/io/StateFile.cpp ${CMAKE_SOURCE_DIR}/libsph/io/AtomicFile.cpp)
set(SPHFOAM_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

add_library(sphFuzzReaders STATIC ${FUZZ_READER_SOURCES})
target_include_directories(sphFuzzReaders PUBLIC ${CMAKE_SOURCE_DIR}/libsph)
target_link_libraries(sphFuzzReaders PUBLIC ${SPHFOAM_YAML_TARGET} fmt::fmt)
target_compile_options(sphFuzzReaders PUBLIC ${SPHFOAM_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
target_link_options(sphFuzzReaders PUBLIC -fsanitize=address,undefined)

foreach(target fuzzDictionary fuzzStateFile)
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cpp)
  target_link_libraries(${target} PRIVATE sphFuzzReaders)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
message(STATUS "sphFoam: libFuzzer targets fuzzDictionary, fuzzStateFile")
