#include "tools/scene/canvas.h"

namespace glint {

namespace {

// Rows top to bottom, three bits each (4 = left column).
struct Glyph {
  char character;
  uint8_t rows[5];
};

constexpr Glyph kFont[] = {
    {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}}, {'2', {7, 1, 7, 4, 7}}, {'3', {7, 1, 7, 1, 7}},
    {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 7, 1, 7}}, {'6', {7, 4, 7, 5, 7}}, {'7', {7, 1, 1, 1, 1}},
    {'8', {7, 5, 7, 5, 7}}, {'9', {7, 5, 7, 1, 7}}, {'a', {2, 5, 7, 5, 5}}, {'b', {6, 5, 6, 5, 6}},
    {'c', {7, 4, 4, 4, 7}}, {'d', {6, 5, 5, 5, 6}}, {'e', {7, 4, 6, 4, 7}}, {'f', {7, 4, 6, 4, 4}},
    {'g', {7, 4, 5, 5, 7}}, {'h', {5, 5, 7, 5, 5}}, {'i', {7, 2, 2, 2, 7}}, {'j', {1, 1, 1, 5, 7}},
    {'k', {5, 5, 6, 5, 5}}, {'l', {4, 4, 4, 4, 7}}, {'m', {5, 7, 7, 5, 5}}, {'n', {6, 5, 5, 5, 5}},
    {'o', {2, 5, 5, 5, 2}}, {'p', {7, 5, 7, 4, 4}}, {'q', {2, 5, 5, 6, 3}}, {'r', {6, 5, 6, 5, 5}},
    {'s', {3, 4, 2, 1, 6}}, {'t', {7, 2, 2, 2, 2}}, {'u', {5, 5, 5, 5, 7}}, {'v', {5, 5, 5, 5, 2}},
    {'w', {5, 5, 7, 7, 5}}, {'x', {5, 5, 2, 5, 5}}, {'y', {5, 5, 2, 2, 2}}, {'z', {7, 1, 2, 4, 7}},
    {'.', {0, 0, 0, 0, 2}}, {'-', {0, 0, 7, 0, 0}}, {'+', {0, 2, 7, 2, 0}}, {'(', {1, 2, 2, 2, 1}},
    {')', {4, 2, 2, 2, 4}}, {'/', {1, 1, 2, 4, 4}}, {'%', {5, 1, 2, 4, 5}}, {':', {0, 2, 0, 2, 0}},
    {'=', {0, 7, 0, 7, 0}}, {'_', {0, 0, 0, 0, 7}}, {',', {0, 0, 0, 2, 4}}, {'#', {5, 7, 5, 7, 5}},
    {'*', {0, 5, 2, 5, 0}}, {'<', {1, 2, 4, 2, 1}}, {'>', {4, 2, 1, 2, 4}}, {'[', {6, 4, 4, 4, 6}},
    {']', {3, 1, 1, 1, 3}}, {' ', {0, 0, 0, 0, 0}}, {'?', {7, 1, 2, 0, 2}},
};

const Glyph& glyph_of(char character) {
  if (character >= 'A' && character <= 'Z') character = static_cast<char>(character - 'A' + 'a');
  for (const Glyph& glyph : kFont)
    if (glyph.character == character) return glyph;
  return kFont[sizeof kFont / sizeof kFont[0] - 1];
}

}  // namespace

Canvas::Canvas(int width, int height, Color background)
    : width_(width), height_(height), pixels_(static_cast<size_t>(width) * height * 4) {
  fill(0, 0, width - 1, height - 1, background);
}

void Canvas::set(int x, int y, Color color) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  uint8_t* pixel = &pixels_[(static_cast<size_t>(y) * width_ + x) * 4];
  pixel[0] = color.r;
  pixel[1] = color.g;
  pixel[2] = color.b;
  pixel[3] = 255;
}

void Canvas::fill(int x0, int y0, int x1, int y1, Color color) {
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) set(x, y, color);
}

void Canvas::text(int x, int y, const std::string& text, Color color) {
  for (char character : text) {
    const Glyph& glyph = glyph_of(character);
    for (int row = 0; row < 5; ++row)
      for (int column = 0; column < 3; ++column)
        if ((glyph.rows[row] >> (2 - column)) & 1)
          fill(x + column * kFontScale, y + row * kFontScale, x + column * kFontScale + kFontScale - 1,
               y + row * kFontScale + kFontScale - 1, color);
    x += kGlyphAdvance;
  }
}

void Canvas::paste(int x, int y, int width, int height, const std::vector<uint8_t>& rgba) {
  for (int row = 0; row < height; ++row) {
    if (y + row < 0 || y + row >= height_) continue;
    for (int column = 0; column < width; ++column) {
      if (x + column < 0 || x + column >= width_) continue;
      const uint8_t* from = &rgba[(static_cast<size_t>(row) * width + column) * 4];
      uint8_t* to = &pixels_[(static_cast<size_t>(y + row) * width_ + x + column) * 4];
      for (int c = 0; c < 4; ++c) to[c] = from[c];
    }
  }
}

}  // namespace glint
