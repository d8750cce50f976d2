#include "engines/Engine.hpp"
#include <cmath>

namespace sph {

// Sums in index order (serial) so the CPU result is reproducible and the CUDA engine, which downloads its
// state and calls the same function, is compared like for like.
template <int D> Diagnostics computeDiagnostics(const ParticleSet<D>& ps, const Vec<D, double>& g) {
    Diagnostics d;
    d.minRho = 1e300;
    d.maxRho = -1e300;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != ParticleKind::fluid) continue;
        double m = ps.m[i], v2 = 0, gx = 0;
        for (int a = 0; a < D; ++a) {
            d.momentum[a] += m * ps.v[a][i];
            v2 += ps.v[a][i] * ps.v[a][i];
            gx += g[a] * ps.x[a][i];
        }
        d.fluidMass += m;
        d.kineticEnergy += 0.5 * m * v2;
        d.internalEnergy += m * ps.e[i];
        d.potentialEnergy -= m * gx;
        d.minRho = std::min(d.minRho, ps.rho[i]);
        d.maxRho = std::max(d.maxRho, ps.rho[i]);
        d.maxSpeed = std::max(d.maxSpeed, std::sqrt(v2));
    }
    return d;
}

template Diagnostics computeDiagnostics<2>(const ParticleSet<2>&, const Vec<2, double>&);
template Diagnostics computeDiagnostics<3>(const ParticleSet<3>&, const Vec<3, double>&);

} // namespace sph
