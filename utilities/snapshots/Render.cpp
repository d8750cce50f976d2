#include "Render.hpp"

#include "BitmapFont.hpp"
#include "core/Error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

namespace sph::snap {

std::vector<double> niceTicks(double lo, double hi, int target) {
    std::vector<double> ticks;
    if (!(hi > lo) || target < 1)
        return ticks;
    const double raw = (hi - lo) / target;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    double step = 10 * p;
    for (double m : {1.0, 2.0, 5.0})
        if (m * p >= raw) {
            step = m * p;
            break;
        }
    // Tick k is k * step (not a running sum) so that 0.3 prints as 0.3.
    for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1)
        ticks.push_back(std::abs(k) < 0.5 ? 0.0 : k * step);
    return ticks;
}

std::vector<std::string> tickLabels(const std::vector<double>& ticks) {
    std::vector<std::string> out;
    if (ticks.empty())
        return out;
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : std::max(std::abs(ticks[0]), 1.0);
    double big = 0;
    for (double t : ticks)
        big = std::max(big, std::abs(t));
    const bool scientific = big >= 1e6 || (big > 0 && step < 1e-4);
    const int decimals = std::max(0, int(std::ceil(-std::log10(step) - 1e-9)));
    for (double t : ticks)
        out.push_back(scientific ? fmt::format("{:.2e}", t) : fmt::format("{:.{}f}", t, decimals));
    return out;
}

Layout layoutFor(const Scene& scene, int width) {
    Layout L;
    L.width = width;
    L.scale = std::max(1, int(std::lround(width / 600.0)));
    const int s = L.scale, pad = 6 * s, textH = kGlyphHeight * s;
    const int titleH = textH + 2 * pad;
    const int barW = 12 * s, tickLen = 3 * s, gap = 2 * s;
    // The ticks depend on the bar's height and the panel's width on the labels: take about 6 ticks, then
    // fewer if the bar turns out too short for them.
    const int labelBlock = textH + pad; // the field label above the bar
    const int minBar = 60 * s;
    auto panelWidth = [&](const std::vector<std::string>& labels) {
        int w = 0;
        for (const auto& l : labels)
            w = std::max(w, textWidth(l, s));
        return std::max(barW + tickLen + gap + w, textWidth(scene.label, s)) + pad;
    };
    L.ticks = niceTicks(scene.lo, scene.hi, 6);
    L.tickLabels = tickLabels(L.ticks);
    const double spanU = scene.uMax - scene.uMin, spanV = scene.vMax - scene.vMin;
    if (!(spanU > 0) || !(spanV > 0))
        throw Error("snapshots: the view window is empty");
    L.plotX0 = pad;
    L.plotY0 = titleH;
    L.plotW = width - 2 * pad - panelWidth(L.tickLabels);
    if (L.plotW < 16)
        throw Error(fmt::format("snapshots: width {} px leaves no room for the picture beside the colour bar",
                                width));
    L.pixelsPerMetre = L.plotW / spanU;
    L.plotH = std::max(1, int(std::lround(spanV * L.pixelsPerMetre)));
    L.uMin = scene.uMin;
    L.vMin = scene.vMin;
    L.vMax = scene.vMax;
    L.vDown = scene.vDown;
    L.height = titleH + std::max(L.plotH, labelBlock + minBar + textH) + pad;
    L.barX0 = L.plotX0 + L.plotW + pad;
    L.barX1 = L.barX0 + barW;
    L.barY0 = titleH + labelBlock;
    L.barY1 = titleH + std::max(L.plotH, labelBlock + minBar);
    // At least two text heights between labels.
    const int fit = std::max(1, (L.barY1 - L.barY0) / (2 * textH));
    if (int(L.ticks.size()) > fit + 1) {
        L.ticks = niceTicks(scene.lo, scene.hi, std::max(1, fit - 1));
        L.tickLabels = tickLabels(L.ticks);
    }
    return L;
}

Image render(const Scene& scene, int width) {
    const Layout L = layoutFor(scene, width);
    Image img(L.width, L.height, kBackground);
    const int s = L.scale;
    const double span = scene.hi - scene.lo;
    auto colourOf = [&](double x) { return viridis(span > 0 ? (x - scene.lo) / span : 0.5); };

    // Far to near: a stable sort keeps the input order where depths tie (every 2D particle).
    std::vector<std::size_t> order(scene.particles.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return scene.particles[a].depth < scene.particles[b].depth;
    });
    const double r = 0.5 * scene.diameter * L.pixelsPerMetre;
    // Discs are clipped to the view window: draw into a picture of the window's size, then copy it in.
    Image plot(L.plotW, L.plotH, kBackground);
    for (std::size_t k : order) {
        const auto& p = scene.particles[k];
        plot.fillDisc(L.pixelU(p.u) - L.plotX0, L.pixelV(p.v) - L.plotY0, r,
                      p.boundary ? kWallGrey : colourOf(p.value));
    }
    for (int j = 0; j < L.plotH; ++j)
        for (int i = 0; i < L.plotW; ++i)
            img.set(L.plotX0 + i, L.plotY0 + j, plot.pixel(i, j));

    img.drawText(L.plotX0, 6 * s, scene.title, s, kInk);

    // Colour bar: row j shows the value at its centre, top row hi, bottom row lo; a one-pixel frame outside.
    const int rows = L.barY1 - L.barY0;
    for (int j = L.barY0; j < L.barY1; ++j) {
        const double f = rows > 1 ? double(L.barY1 - 1 - j) / (rows - 1) : 0.5;
        img.fillRect(L.barX0, j, L.barX1, j + 1, viridis(f));
    }
    img.fillRect(L.barX0 - 1, L.barY0 - 1, L.barX1 + 1, L.barY0, kInk);
    img.fillRect(L.barX0 - 1, L.barY1, L.barX1 + 1, L.barY1 + 1, kInk);
    img.fillRect(L.barX0 - 1, L.barY0, L.barX0, L.barY1, kInk);
    img.fillRect(L.barX1, L.barY0, L.barX1 + 1, L.barY1, kInk);
    img.drawText(L.barX0, L.barY0 - kGlyphHeight * s - 6 * s, scene.label, s, kInk);
    for (std::size_t t = 0; t < L.ticks.size(); ++t) {
        const double f = span > 0 ? (L.ticks[t] - scene.lo) / span : 0.5;
        const int j = L.barY1 - 1 - int(std::lround(f * (rows - 1)));
        img.fillRect(L.barX1, j, L.barX1 + 3 * s, j + std::max(1, s / 2), kInk);
        img.drawText(L.barX1 + 5 * s, j - kGlyphHeight * s / 2, L.tickLabels[t], s, kInk);
    }
    return img;
}

} // namespace sph::snap
