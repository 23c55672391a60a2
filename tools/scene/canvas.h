// An RGBA image to draw charts, legends and titles into, with a tiny
// built-in 3x5 bitmap font, so no font or plotting library is needed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace glint {

struct Color {
  uint8_t r, g, b;
};

class Canvas {
 public:
  // Each font pixel is drawn as a kFontScale x kFontScale block.
  static constexpr int kFontScale = 2;
  static constexpr int kGlyphAdvance = 4 * kFontScale;
  static constexpr int kGlyphHeight = 5 * kFontScale;

  Canvas(int width, int height, Color background);

  int width() const { return width_; }
  int height() const { return height_; }
  void set(int x, int y, Color color);
  void fill(int x0, int y0, int x1, int y1, Color color);
  // Text with its top-left corner at (x, y); letters in one case, anything
  // the font lacks as '?'.
  void text(int x, int y, const std::string& text, Color color);
  static int text_width(const std::string& text) { return static_cast<int>(text.size()) * kGlyphAdvance; }
  // Copies an RGBA image (rows top first) with its top-left corner at (x, y).
  void paste(int x, int y, int width, int height, const std::vector<uint8_t>& rgba);
  const std::vector<uint8_t>& pixels() const { return pixels_; }

 private:
  int width_, height_;
  std::vector<uint8_t> pixels_;
};

}  // namespace glint
