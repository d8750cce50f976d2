#pragma once
// The readings of system/probesDict's probes (point pressures, wall pressure sensors, free-surface height
// gauges) from one particle state. The probes utility takes them at every written time; sphFoam takes them
// during the run when controlDict's probeInterval is set (run/RunTimeProbes.hpp). Both go through this class,
// so the two agree reading for reading.
#include "physics/EquationOfState.hpp"
#include "physics/SphParams.hpp"
#include "post/ProbesSettings.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace sph {

struct ProbeReadings {
    std::vector<double> p;      // Pa, one per pressureProbes entry (0 where dry)
    std::vector<double> pWall;  // Pa, one per wallPressureProbes entry
    std::vector<double> height; // m above the floor, one per gauge line
    std::size_t dry = 0;        // point probes that read dry
};

template <int D> class ProbeSampler {
  public:
    // Checks settings against the state `first` (its dimension; a boundaryForce sensor needs boundary
    // particles behind its face) and fixes the resolution-dependent sampling points from meta.dx (the offset
    // 2.6 dx and the point spacing dx/2 of the wall sensors). prm, the solver's parameters, is needed only
    // when some sensor reads by boundaryForce (its kernel, h and boundary model); otherwise it may be empty.
    // Throws Error naming the probe at fault.
    ProbeSampler(ProbesSettings settings, const TaitParams<double>& eos, const CaseMeta& meta,
                 std::optional<SphParams<D, double>> prm, const ParticleSet<D>& first);

    ProbeReadings sample(const ParticleSet<D>& ps) const;

    // The particles of ps (in ps's order) that some reading can depend on: those within twice the larger of
    // the interpolation and interaction radii (plus dx) of a sampling point, a sensor footprint or a gauge
    // line. Why: during the run a 3D state has a million particles, of which the probes read a few thousand;
    // sample(nearProbes(ps)) equals sample(ps) to the round-off of the summation order.
    ParticleSet<D> nearProbes(const ParticleSet<D>& ps) const;

    bool empty() const;
    const ProbesSettings& settings() const { return s_; }
    // Each output file's probe positions (a gauge's is the foot of its line, on the floor) and its '#' notes
    // (what is sampled and how; timeNote says how the values are averaged in time).
    std::vector<Point3> pressurePositions() const { return s_.points.pressureProbes; }
    std::vector<Point3> wallPositions() const;
    std::vector<Point3> gaugePositions() const;
    std::vector<std::string> pressureNotes(const std::string& timeNote) const;
    std::vector<std::string> wallNotes(const std::string& timeNote) const;
    std::vector<std::string> heightNotes(const std::string& timeNote) const;

  private:
    bool anyMethod(WallPressureMethod m) const;

    ProbesSettings s_;
    TaitParams<double> eos_;
    CaseMeta meta_;
    std::optional<SphParams<D, double>> prm_;
    std::vector<WallPressureMethod> methods_;                 // each wall sensor's method
    std::vector<std::vector<std::array<double, D>>> patches_; // shepard/extrapolated sampling points
    std::vector<double> offsets_;          // m, their distance from the face (0: boundaryForce)
    std::vector<std::string> sensorNotes_; // one line per wall sensor
    std::vector<Point3> lines_;            // gauge lines (x, 0, z)
};

// The gauge lines of a case: 2D uses the x positions (and the x of any (x, z) entries), 3D needs (x, z)
// pairs.
std::vector<Point3> gaugeLines(const ProbesDict& d, int dimension);

} // namespace sph
