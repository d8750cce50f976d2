#include "case/ResolveTait.hpp"

#include "core/Error.hpp"

#include <cmath>
#include <fmt/format.h>

namespace sph {

TaitParams<double> resolveTait(const TransportProperties& tp, const Gravity& g, const CaseMeta& meta) {
    // The dictionary reader rejects these already; repeated here because the solver and tests may build a
    // TransportProperties by hand.
    if (tp.c0 && tp.B) throw Error("transportProperties: give either c0 or B, not both");
    if (!(tp.rho0 > 0) || !(tp.gamma > 0))
        throw Error(fmt::format("transportProperties: rho0 ({}) and gamma ({}) must be positive", tp.rho0, tp.gamma));

    TaitParams<double> e{};
    e.rho0 = tp.rho0;
    e.gamma = tp.gamma;
    if (tp.c0) {
        e.c0 = *tp.c0;
    } else if (tp.B) {
        e.c0 = std::sqrt(tp.gamma * *tp.B / tp.rho0); // from B = rho0 c0^2 / gamma
    } else {
        const double gMag = std::sqrt(g.value[0] * g.value[0] + g.value[1] * g.value[1] + g.value[2] * g.value[2]);
        const double c2 = tp.c0Factor * gMag * meta.fluidHeight; // Monaghan 1994: c0^2 = 200 g H
        if (!(c2 > 0))
            throw Error(fmt::format("cannot derive the speed of sound: c0Factor |g| H = {} * {} * {} is not "
                                    "positive; give c0 or B in constant/transportProperties",
                                    tp.c0Factor, gMag, meta.fluidHeight));
        e.c0 = std::sqrt(c2);
    }
    if (!(e.c0 > 0) || !std::isfinite(e.c0))
        throw Error(fmt::format("transportProperties: speed of sound c0 = {} must be positive and finite", e.c0));
    e.B = tp.B ? *tp.B : tp.rho0 * e.c0 * e.c0 / tp.gamma;
    return e;
}

} // namespace sph
