#pragma once
// What a time integrator carries from one step into the next beyond the particle state, so that a restart can
// continue exactly: leapfrog reuses the rates of its last evaluation (taken at the predicted state, so they
// cannot be re-derived from the stored state). Predictor-corrector and symplectic carry nothing: each step
// starts with a fresh evaluation. Stored in the state file (version 2) next to the particles, in their order.
#include <array>
#include <cstddef>
#include <vector>

namespace sph {

template <int D> struct CarriedState {
    std::array<std::vector<double>, D> dvdt; // m/s^2, acceleration
    std::array<std::vector<double>, D> xsph; // m/s, XSPH velocity correction
    std::vector<double> drhodt;              // kg/m^3/s
    std::vector<double> dedt;                // J/kg/s
    // s, the smallest stable step of these rates over the fluid particles, before maxCo and maxDeltaT: the
    // step-size rule of the next step needs it, and it depends on per-pair data the rates do not keep.
    double stableDeltaT = 0;

    std::size_t size() const { return drhodt.size(); }
    bool empty() const { return drhodt.empty(); }

    void resize(std::size_t n) {
        for (int k = 0; k < D; ++k) {
            dvdt[k].resize(n);
            xsph[k].resize(n);
        }
        drhodt.resize(n);
        dedt.resize(n);
    }
    void clear() {
        resize(0);
        stableDeltaT = 0;
    }
    // Moves entry i to j (j <= i), for compacting after particles are removed.
    void moveEntry(std::size_t i, std::size_t j) {
        for (int k = 0; k < D; ++k) {
            dvdt[k][j] = dvdt[k][i];
            xsph[k][j] = xsph[k][i];
        }
        drhodt[j] = drhodt[i];
        dedt[j] = dedt[i];
    }
};

} // namespace sph
