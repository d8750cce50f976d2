sphfoam_app(surgeFront surgeFront/surgeFront.cpp)
sphfoam_app(probes probes/probes.cpp)

# snapshots writes PNG pictures through libpng (Debian libpng-dev): optional, so that a machine without it
# (the GPU machine) still builds everything else; nothing else depends on it. Its library holds what the unit
# tests check (colour map, font, rasteriser, PNG coding, dictionary); the executable lands next to surgeFront
# and probes, where the case scripts look.
find_package(PNG)
if(PNG_FOUND)
  message(STATUS "sphFoam: snapshots utility ON (libpng ${PNG_VERSION_STRING})")
  add_library(sphSnapshots STATIC snapshots/BitmapFont.cpp snapshots/ColourMap.cpp snapshots/Image.cpp
                                  snapshots/Render.cpp snapshots/SnapshotsSettings.cpp)
  target_include_directories(sphSnapshots PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/snapshots)
  target_link_libraries(sphSnapshots PUBLIC sph PNG::PNG)
  target_compile_options(sphSnapshots PRIVATE -Wall -Wextra)
  sphfoam_app(snapshots snapshots/snapshots.cpp)
  target_link_libraries(snapshots PRIVATE sphSnapshots)
else()
  message(STATUS "sphFoam: snapshots utility OFF (libpng not found; Debian: libpng-dev)")
endif()
