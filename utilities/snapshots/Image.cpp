#include "Image.hpp"

#include "BitmapFont.hpp"
#include "core/Error.hpp"

#include <algorithm>
#include <cmath>
#include <png.h>
#include <string>

namespace sph::snap {

Image::Image(int width, int height, Rgb background) : w_(width), h_(height) {
    if (width <= 0 || height <= 0)
        throw Error("snapshots: image size " + std::to_string(width) + " x " + std::to_string(height) +
                    " px is not positive");
    rgb_.resize(std::size_t(w_) * std::size_t(h_) * 3);
    for (std::size_t p = 0; p < rgb_.size(); p += 3)
        std::copy(background.begin(), background.end(), rgb_.begin() + std::ptrdiff_t(p));
}

Rgb Image::pixel(int i, int j) const {
    const std::size_t p = (std::size_t(j) * std::size_t(w_) + std::size_t(i)) * 3;
    return {rgb_.at(p), rgb_.at(p + 1), rgb_.at(p + 2)};
}

void Image::set(int i, int j, const Rgb& c) {
    if (i < 0 || j < 0 || i >= w_ || j >= h_)
        return;
    const std::size_t p = (std::size_t(j) * std::size_t(w_) + std::size_t(i)) * 3;
    rgb_[p] = c[0];
    rgb_[p + 1] = c[1];
    rgb_[p + 2] = c[2];
}

void Image::fillRect(int i0, int j0, int i1, int j1, const Rgb& c) {
    for (int j = std::max(j0, 0); j < std::min(j1, h_); ++j)
        for (int i = std::max(i0, 0); i < std::min(i1, w_); ++i)
            set(i, j, c);
}

void Image::fillDisc(double cx, double cy, double r, const Rgb& c) {
    if (!std::isfinite(cx) || !std::isfinite(cy))
        return;
    set(int(std::floor(cx)), int(std::floor(cy)), c);
    const int i0 = int(std::floor(cx - r)), i1 = int(std::ceil(cx + r));
    const int j0 = int(std::floor(cy - r)), j1 = int(std::ceil(cy + r));
    if (i1 < 0 || j1 < 0 || i0 >= w_ || j0 >= h_)
        return;
    for (int j = std::max(j0, 0); j <= std::min(j1, h_ - 1); ++j)
        for (int i = std::max(i0, 0); i <= std::min(i1, w_ - 1); ++i) {
            const double dx = i + 0.5 - cx, dy = j + 0.5 - cy;
            if (dx * dx + dy * dy <= r * r)
                set(i, j, c);
        }
}

void Image::drawText(int i, int j, std::string_view text, int scale, const Rgb& c) {
    for (std::size_t n = 0; n < text.size(); ++n)
        for (int row = 0; row < kGlyphHeight; ++row)
            for (int col = 0; col < kGlyphWidth; ++col)
                if (glyphPixel(text[n], col, row)) {
                    const int x = i + (int(n) * kGlyphAdvance + col) * scale, y = j + row * scale;
                    fillRect(x, y, x + scale, y + scale, c);
                }
}

// The simplified API (libpng >= 1.6) reports errors through png_image::message instead of longjmp, which
// keeps libpng's C error handling away from C++ stack frames.
std::vector<std::uint8_t> encodePng(const Image& image) {
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    png.width = png_uint_32(image.width());
    png.height = png_uint_32(image.height());
    png.format = PNG_FORMAT_RGB;
    const png_int_32 stride = png_int_32(image.width() * 3);
    png_alloc_size_t size = 0;
    if (!png_image_write_get_memory_size(png, size, 0, image.bytes().data(), stride, nullptr))
        throw Error(std::string("snapshots: libpng could not size the PNG: ") + png.message);
    std::vector<std::uint8_t> out(size);
    if (!png_image_write_to_memory(&png, out.data(), &size, 0, image.bytes().data(), stride, nullptr))
        throw Error(std::string("snapshots: libpng could not encode the PNG: ") + png.message);
    out.resize(size);
    return out;
}

Image decodePng(const std::vector<std::uint8_t>& data, const std::string& what) {
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&png, data.data(), data.size()))
        throw Error(what + ": not a PNG libpng can read: " + png.message);
    png.format = PNG_FORMAT_RGB;
    Image img(int(png.width), int(png.height), {0, 0, 0});
    std::vector<std::uint8_t> buf(PNG_IMAGE_SIZE(png));
    if (!png_image_finish_read(&png, nullptr, buf.data(), 0, nullptr)) {
        png_image_free(&png);
        throw Error(what + ": libpng could not decode the PNG: " + png.message);
    }
    for (int j = 0; j < img.height(); ++j)
        for (int i = 0; i < img.width(); ++i) {
            const std::size_t p = (std::size_t(j) * std::size_t(img.width()) + std::size_t(i)) * 3;
            img.set(i, j, {buf[p], buf[p + 1], buf[p + 2]});
        }
    return img;
}

} // namespace sph::snap
