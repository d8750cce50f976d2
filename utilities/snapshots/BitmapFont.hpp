#pragma once
// The built-in 5x7 bitmap font of the snapshots pictures (titles, colour-bar labels): no font library needed.
#include <string_view>

namespace sph::snap {

inline constexpr int kGlyphWidth = 5;   // columns of ink
inline constexpr int kGlyphHeight = 7;  // rows of ink
inline constexpr int kGlyphAdvance = 6; // columns from one character to the next (one blank column)

// The glyph of c as 7 rows of 5 '#'/'.' characters separated by spaces; a character the font lacks is a box.
const char* glyphRows(char c);
// Whether the glyph of c has ink at (column, row), row 0 at the top; false outside the 5x7 cell.
bool glyphPixel(char c, int column, int row);
// Width in pixels of text drawn at `scale` pixels per font pixel (without the trailing blank column).
int textWidth(std::string_view text, int scale);

} // namespace sph::snap
