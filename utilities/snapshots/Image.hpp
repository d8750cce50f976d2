#pragma once
// An 8-bit RGB raster with the few drawing operations the snapshots pictures need: filled rectangles, filled
// discs and bitmap-font text. Pixel (0, 0) is the top-left corner; pixel (i, j) covers [i, i+1) x [j, j+1),
// so its centre is (i + 0.5, j + 0.5). No anti-aliasing: a disc has exactly the colour of its value.
#include "ColourMap.hpp"

#include <string_view>
#include <vector>

namespace sph::snap {

class Image {
  public:
    Image(int width, int height, Rgb background);

    int width() const { return w_; }
    int height() const { return h_; }
    Rgb pixel(int i, int j) const;
    void set(int i, int j, const Rgb& c); // ignores pixels outside the image
    // Rows top to bottom, 3 bytes per pixel: the layout libpng writes.
    const std::vector<std::uint8_t>& bytes() const { return rgb_; }

    // Pixels [i0, i1) x [j0, j1), clipped to the image.
    void fillRect(int i0, int j0, int i1, int j1, const Rgb& c);
    // Pixels whose centre lies within radius r of (cx, cy), clipped to the image; a disc smaller than a
    // pixel still paints the pixel holding its centre, so that no particle disappears at a coarse width.
    void fillDisc(double cx, double cy, double r, const Rgb& c);
    // Text with its top-left corner at (i, j), `scale` pixels per font pixel.
    void drawText(int i, int j, std::string_view text, int scale, const Rgb& c);

  private:
    int w_, h_;
    std::vector<std::uint8_t> rgb_;
};

// PNG (8-bit RGB, no interlace) of the image, through libpng's simplified API; throws sph::Error on failure.
std::vector<std::uint8_t> encodePng(const Image& image);
// Decodes a PNG (any colour type libpng reads, converted to 8-bit RGB); throws sph::Error naming `what`.
Image decodePng(const std::vector<std::uint8_t>& data, const std::string& what);

} // namespace sph::snap
