#include "ColourMap.hpp"

#include <cmath>

namespace sph::snap {

namespace {

// viridis sampled at s = 0, 1/9, ..., 1: the ten colours of viridisLite::viridis(10) (R), which samples
// Matplotlib's 256-entry table. Linear interpolation between them stays within a few sRGB levels of the
// table.
constexpr std::array<Rgb, 10> kAnchors{{{0x44, 0x01, 0x54},
                                        {0x48, 0x28, 0x78},
                                        {0x3e, 0x49, 0x89},
                                        {0x31, 0x68, 0x8e},
                                        {0x26, 0x82, 0x8e},
                                        {0x1f, 0x9e, 0x89},
                                        {0x35, 0xb7, 0x79},
                                        {0x6e, 0xce, 0x58},
                                        {0xb5, 0xde, 0x2b},
                                        {0xfd, 0xe7, 0x25}}};

double linear(std::uint8_t v) {
    const double c = v / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

} // namespace

Rgb viridis(double s) {
    if (!(s > 0))
        return kAnchors.front();
    if (s >= 1)
        return kAnchors.back();
    const double u = s * double(kAnchors.size() - 1);
    const auto i = std::size_t(u);
    const double f = u - double(i);
    Rgb c;
    for (std::size_t k = 0; k < 3; ++k)
        c[k] = std::uint8_t(std::lround((1 - f) * kAnchors[i][k] + f * kAnchors[i + 1][k]));
    return c;
}

double relativeLuminance(const Rgb& c) {
    return 0.2126 * linear(c[0]) + 0.7152 * linear(c[1]) + 0.0722 * linear(c[2]);
}

} // namespace sph::snap
