add_executable(surgeFront surgeFront/surgeFront.cpp)
target_link_libraries(surgeFront PRIVATE sph)
add_executable(probes probes/probes.cpp)
target_link_libraries(probes PRIVATE sph)
