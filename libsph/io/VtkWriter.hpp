#pragma once
// Legacy VTK (version 3.0, DATASET POLYDATA with VERTICES) particle files and the ParaView ".vtk.series"
// index. Written by us (no VTK library); binary (big-endian, as the legacy format requires) or ascii.
#include "case/CaseConfig.hpp"
#include "particles/ParticleSet.hpp"
#include "physics/EquationOfState.hpp"
#include <filesystem>
#include <string>
#include <vector>

namespace sph {

// Point data: velocity (3 components, z = 0 in 2D), density, pressure, internalEnergy, type (0 fluid,
// 1 boundary), id. Points are 3D (z = 0 in 2D).
template <int D>
void writeVtk(const std::filesystem::path& file, const ParticleSet<D>& ps, const TaitParams<double>& eos,
              WriteFormat format, double time);

// <case>/VTK/<caseName>.vtk.series, rewritten atomically after each VTK file; existing entries with a time
// >= the new one are dropped first, so a restart from an earlier time replaces the later entries.
class VtkSeries {
  public:
    explicit VtkSeries(std::filesystem::path seriesFile); // loads existing entries if the file exists
    void add(const std::string& fileName, double time);   // fileName relative to the series file's folder
    const std::filesystem::path& path() const { return path_; }

  private:
    void write() const;
    std::filesystem::path path_;
    std::vector<std::pair<std::string, double>> entries_;
};

} // namespace sph
