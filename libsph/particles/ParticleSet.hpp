#pragma once
// The host-side particle state as a structure of arrays, templated on the dimension. This is what the
// pre-processor seeds, what the restart files hold and what engines upload from and download to.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sph {

enum class ParticleKind : std::uint8_t { fluid = 0, boundary = 1 };

// Case-wide facts fixed by the pre-processor and carried with the state, so the solver and post-processors
// need not re-derive them from seedDict.
struct CaseMeta {
    int dimension = 2;
    double dx = 0;              // m, fluid particle spacing
    double fluidHeight = 0;     // m, initial height H of the fluid (free surface minus floor), for c0^2 = 200 g H
    double floorLevel = 0;      // m, lowest fluid seed level minus dx/2
    std::array<double, 3> domainMin{0, 0, 0}; // m, computational domain; particles leaving it are out of domain
    std::array<double, 3> domainMax{0, 0, 0};
};

template <int D> struct ParticleSet {
    std::array<std::vector<double>, D> x; // m
    std::array<std::vector<double>, D> v; // m/s
    std::vector<double> rho;              // kg/m^3
    std::vector<double> e;                // J/kg, specific internal energy
    std::vector<double> m;                // kg (2D: kg/m)
    std::vector<ParticleKind> kind;
    std::vector<std::int64_t> id;         // stable identity, 0..N-1 at seeding

    std::size_t size() const { return rho.size(); }

    void resize(std::size_t n) {
        for (int k = 0; k < D; ++k) {
            x[k].resize(n);
            v[k].resize(n);
        }
        rho.resize(n);
        e.resize(n);
        m.resize(n);
        kind.resize(n);
        id.resize(n);
    }

    std::size_t countKind(ParticleKind k) const {
        std::size_t c = 0;
        for (auto t : kind) c += (t == k);
        return c;
    }
};

// The time-stepping position carried with the state so that a restart continues exactly.
struct TimeState {
    double time = 0;      // s
    std::int64_t step = 0;
    double deltaT = 0;    // s, the last step taken (or the initial step before the first)
};

} // namespace sph
