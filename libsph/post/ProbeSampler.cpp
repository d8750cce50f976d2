#include "post/ProbeSampler.hpp"

#include "core/Error.hpp"
#include "physics/NeighbourContribution.hpp"
#include "post/HeightGauge.hpp"
#include "post/ShepardInterpolation.hpp"
#include "post/WallForceProbe.hpp"
#include "post/WallPressureProbe.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace sph {

std::vector<Point3> gaugeLines(const ProbesDict& d, int dimension) {
    std::vector<Point3> lines;
    if (dimension == 3 && !d.gaugeX.empty())
        throw Error("probesDict: heightGauges of a 3D case need (x, z) pairs, not single x values");
    for (double x : d.gaugeX)
        lines.push_back({x, 0, 0});
    for (const auto& p : d.gauges)
        lines.push_back({p[0], 0, dimension == 3 ? p[2] : 0});
    return lines;
}

namespace {

void checkDimension(const ProbesSettings& s, int dimension) {
    for (std::size_t i = 0; i < s.pressureProbeComponents.size(); ++i)
        if (s.pressureProbeComponents[i] != dimension)
            throw Error(fmt::format("probesDict: pressureProbes[{}] has {} components but the case is {}D", i,
                                    s.pressureProbeComponents[i], dimension));
    if (!s.wallProbes.empty() && s.wallProbeComponents != dimension)
        throw Error(fmt::format("probesDict: wallPressureProbes have {} components but the case is {}D",
                                s.wallProbeComponents, dimension));
}

template <int D> std::array<double, D> toPoint(const Point3& p) {
    std::array<double, D> x;
    x[0] = p[0];
    x[1] = p[1];
    if constexpr (D == 3)
        x[2] = p[2];
    return x;
}

} // namespace

template <int D>
ProbeSampler<D>::ProbeSampler(ProbesSettings settings, const TaitParams<double>& eos, const CaseMeta& meta,
                              std::optional<SphParams<D, double>> prm, const ParticleSet<D>& first)
    : s_(std::move(settings)), eos_(eos), meta_(meta), prm_(std::move(prm)) {
    checkDimension(s_, D);
    lines_ = gaugeLines(s_.points, D);
    for (const auto& w : s_.wallProbes) {
        const auto method = w.method.value_or(s_.wallMethod);
        methods_.push_back(method);
        const char* shape = D == 2 ? "segment" : "disc";
        if (method == WallPressureMethod::boundaryForce) {
            if (!prm_)
                throw Error("internal: a boundaryForce wall probe needs the solver's parameters");
            const auto fp = wallForceFootprint(first, w, meta.dx, interactionRadius(*prm_));
            if (fp.particles.empty())
                throw Error(
                    fmt::format("wall probe '{}': no boundary particle lies behind its face within {:g} "
                                "m of the centre; check position and normal (from the wall into the "
                                "fluid)",
                                w.name, std::max(w.radius, meta.dx / 2)));
            patches_.emplace_back();
            offsets_.push_back(0);
            sensorNotes_.push_back(fmt::format(
                "wall probe {} '{}': centre ({:g} {:g} {:g}) m, normal ({:g} {:g} {:g}), {} radius {:g} m: "
                "normal force of the fluid on the {} boundary particles behind it ({} in the layer at the "
                "face, area {:g} {}) per area",
                patches_.size() - 1, w.name, w.centre[0], w.centre[1], w.centre[2], w.normal[0], w.normal[1],
                w.normal[2], shape, w.radius, fp.particles.size(), fp.faceParticles, fp.area,
                D == 2 ? "m" : "m^2"));
            continue;
        }
        // Default 2.6 dx, the interpolation support radius: no kernel reaches behind the face into the gap
        // that dynamic boundary particles keep free of fluid (WallPressureProbe.hpp).
        const double offset = w.offset.value_or(defaultWallProbeOffset(meta.dx));
        patches_.push_back(wallPatchPoints<D>(w, offset, meta.dx / 2));
        offsets_.push_back(offset);
        sensorNotes_.push_back(fmt::format(
            "wall probe {} '{}': centre ({:g} {:g} {:g}) m, normal ({:g} {:g} {:g}), {} radius {:g} m, {} "
            "sampling points {:g} m inside the fluid; pressure = mean over the points (dry = 0) of {}",
            patches_.size() - 1, w.name, w.centre[0], w.centre[1], w.centre[2], w.normal[0], w.normal[1],
            w.normal[2], shape, w.radius, patches_.back().size(), offset,
            method == WallPressureMethod::extrapolated
                ? "the first-order corrected linear fit at the point, extrapolated to the face"
                : "the Shepard interpolation"));
    }
}

template <int D> bool ProbeSampler<D>::empty() const {
    return s_.points.pressureProbes.empty() && s_.wallProbes.empty() && lines_.empty();
}

template <int D> bool ProbeSampler<D>::anyMethod(WallPressureMethod m) const {
    return std::find(methods_.begin(), methods_.end(), m) != methods_.end();
}

template <int D> ProbeReadings ProbeSampler<D>::sample(const ParticleSet<D>& ps) const {
    ProbeReadings r;
    const FluidInterpolator<D> interp(ps, kInterpolationHOverDx * meta_.dx);
    const auto pressure = particlePressures(ps, eos_);
    for (const auto& p : s_.points.pressureProbes) {
        const auto s = interp.interpolate(toPoint<D>(p), pressure);
        r.dry += s.dry;
        r.p.push_back(s.value);
    }
    std::optional<FluidInterpolator<D>> search;
    if (anyMethod(WallPressureMethod::boundaryForce))
        search.emplace(wallForceNeighbourSearch(ps, *prm_));
    for (std::size_t n = 0; n < s_.wallProbes.size(); ++n) {
        const auto& w = s_.wallProbes[n];
        switch (methods_[n]) {
        case WallPressureMethod::boundaryForce: {
            const auto fp = wallForceFootprint(ps, w, meta_.dx, interactionRadius(*prm_));
            r.pWall.push_back(wallForcePressure(*prm_, ps, *search, fp, w.normal).value);
            break;
        }
        case WallPressureMethod::extrapolated:
            r.pWall.push_back(
                wallPatchPressureExtrapolated(interp, pressure, patches_[n], w.normal, offsets_[n]).value);
            break;
        case WallPressureMethod::shepard:
            r.pWall.push_back(wallPatchPressure(interp, pressure, patches_[n]).value);
            break;
        }
    }
    for (const auto& l : lines_) {
        GaugePosition<D> pos;
        pos[0] = l[0];
        if constexpr (D == 3)
            pos[1] = l[2];
        r.height.push_back(gaugeHeight(interp, pos, meta_.floorLevel, meta_.dx, s_.heightMethod));
    }
    return r;
}

template <int D> ParticleSet<D> ProbeSampler<D>::nearProbes(const ParticleSet<D>& ps) const {
    // reach: how far a particle can be from a sampling point and still enter a reading (the interpolation
    // kernel's support, the pair forces' interaction radius), doubled for the wall-force sums (a boundary
    // particle behind the face and its fluid neighbours), plus dx for safety.
    double radius = 2 * kInterpolationHOverDx * meta_.dx;
    if (prm_)
        radius = std::max(radius, double(interactionRadius(*prm_)));
    const double reach = 2 * radius + meta_.dx;
    struct Box {
        std::array<double, D> lo, hi;
    };
    std::vector<Box> boxes;
    const auto around = [&](const std::array<double, D>& c, double r) {
        Box b;
        for (int k = 0; k < D; ++k) {
            b.lo[k] = c[k] - r;
            b.hi[k] = c[k] + r;
        }
        boxes.push_back(b);
    };
    for (const auto& p : s_.points.pressureProbes)
        around(toPoint<D>(p), reach);
    for (std::size_t n = 0; n < s_.wallProbes.size(); ++n) {
        const auto& w = s_.wallProbes[n];
        if (methods_[n] == WallPressureMethod::boundaryForce)
            around(toPoint<D>(w.centre), std::max(w.radius, meta_.dx / 2) + reach);
        if (patches_[n].empty())
            continue;
        // One box around all of a sensor's points (a patch is small), so a particle is tested against a
        // dozen boxes, not against every sampling point.
        Box b{patches_[n][0], patches_[n][0]};
        for (const auto& q : patches_[n])
            for (int k = 0; k < D; ++k) {
                b.lo[k] = std::min(b.lo[k], q[k]);
                b.hi[k] = std::max(b.hi[k], q[k]);
            }
        for (int k = 0; k < D; ++k) {
            b.lo[k] -= reach;
            b.hi[k] += reach;
        }
        boxes.push_back(b);
    }
    for (const auto& l : lines_) { // the whole vertical line
        Box b;
        b.lo.fill(0);
        b.hi.fill(0);
        b.lo[0] = l[0] - reach;
        b.hi[0] = l[0] + reach;
        b.lo[1] = -HUGE_VAL;
        b.hi[1] = HUGE_VAL;
        if constexpr (D == 3) {
            b.lo[2] = l[2] - reach;
            b.hi[2] = l[2] + reach;
        }
        boxes.push_back(b);
    }
    // Flagged in parallel (a million particles in 3D), gathered in order.
    const long long n = (long long)ps.size();
    std::vector<unsigned char> near(ps.size(), 0);
#pragma omp parallel for schedule(static)
    for (long long i = 0; i < n; ++i)
        for (const auto& b : boxes) {
            bool in = true;
            for (int k = 0; k < D && in; ++k)
                in = ps.x[k][std::size_t(i)] >= b.lo[k] && ps.x[k][std::size_t(i)] <= b.hi[k];
            if (in) {
                near[std::size_t(i)] = 1;
                break;
            }
        }
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (near[i])
            keep.push_back(i);
    ParticleSet<D> out;
    out.resize(keep.size());
    for (std::size_t j = 0; j < keep.size(); ++j) {
        const std::size_t i = keep[j];
        for (int k = 0; k < D; ++k) {
            out.x[k][j] = ps.x[k][i];
            out.v[k][j] = ps.v[k][i];
        }
        out.rho[j] = ps.rho[i];
        out.e[j] = ps.e[i];
        out.m[j] = ps.m[i];
        out.kind[j] = ps.kind[i];
        out.id[j] = ps.id[i];
    }
    return out;
}

template <int D> std::vector<Point3> ProbeSampler<D>::wallPositions() const {
    std::vector<Point3> c;
    for (const auto& w : s_.wallProbes)
        c.push_back(w.centre);
    return c;
}

template <int D> std::vector<Point3> ProbeSampler<D>::gaugePositions() const {
    auto l = lines_;
    for (auto& p : l)
        p[1] = meta_.floorLevel;
    return l;
}

template <int D> std::vector<std::string> ProbeSampler<D>::pressureNotes(const std::string& timeNote) const {
    return {
        "p (Pa): point probes, Shepard-normalised SPH interpolation of the fluid pressure (Wendland C2, h = "
        "1.3 dx), 0 where dry",
        "spatial averaging: none (single points)", timeNote};
}

template <int D> std::vector<std::string> ProbeSampler<D>::wallNotes(const std::string& timeNote) const {
    // One description per method in use (a sensor may choose its own, wallPressureProbes[i].method).
    std::vector<std::string> notes;
    if (anyMethod(WallPressureMethod::boundaryForce))
        notes.push_back(
            "pWall (Pa): wall pressure sensors, method boundaryForce: the normal component of the "
            "fluid-boundary pair forces of the momentum equation (the solver's kernel, h and boundary model) "
            "on "
            "the boundary particles behind each face, divided by the wall area those particles stand for "
            "(Newton's third law: the load the wall carries)");
    if (anyMethod(WallPressureMethod::extrapolated))
        notes.push_back(
            "pWall (Pa): wall pressure sensors, method extrapolated: at points of a wall patch moved offset "
            "into "
            "the fluid (default 2h = 2.6 dx), the pressure and its gradient from the first-order corrected "
            "kernel fit (Liu & Liu 2006; Wendland C2, h = 1.3 dx), extrapolated linearly back to the face, "
            "averaged over the patch (Shepard value where the fit is singular)");
    if (anyMethod(WallPressureMethod::shepard))
        notes.push_back(
            "pWall (Pa): wall pressure sensors, method shepard: Shepard-interpolated fluid pressure "
            "(Wendland "
            "C2, h = 1.3 dx) averaged over a wall patch moved offset into the fluid (default 2h = 2.6 dx: no "
            "kernel reaches into the gap dynamic boundary particles keep between the wall and the fluid, "
            "where "
            "a point dx/2 off the face reads about half the load)");
    notes.insert(notes.end(), sensorNotes_.begin(), sensorNotes_.end());
    notes.push_back(timeNote);
    return notes;
}

template <int D> std::vector<std::string> ProbeSampler<D>::heightNotes(const std::string& timeNote) const {
    const char* method = s_.heightMethod == GaugeMethod::floorConnected
                             ? "floorConnected (first crossing above the floor; splashes above a gap ignored)"
                             : "highestCrossing (highest crossing)";
    return {fmt::format("height (m above the floor y = {:g} m): fluid fraction phi = 0.5 along the vertical "
                        "line, method {}",
                        meta_.floorLevel, method),
            timeNote};
}

template class ProbeSampler<2>;
template class ProbeSampler<3>;

} // namespace sph
