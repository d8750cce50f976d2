sphfoam_app(surgeFront surgeFront/surgeFront.cpp)
sphfoam_app(probes probes/probes.cpp)
