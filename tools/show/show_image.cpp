#include "tools/show/show_image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "runtime/framebuffer.h"
#include "tools/scene/scene_input.h"

namespace glint {

namespace {

// Nine points of matplotlib's viridis, interpolated linearly between.
constexpr Color kViridis[] = {{68, 1, 84},    {72, 40, 120},  {62, 73, 137},  {49, 104, 142}, {38, 130, 142},
                              {31, 158, 137}, {53, 183, 121}, {110, 206, 88}, {253, 231, 37}};
// Blue through white to red, for values either side of the range's middle.
constexpr Color kDiverging[] = {{59, 76, 192}, {221, 221, 221}, {180, 4, 38}};

template <size_t kCount>
Color interpolate(const Color (&points)[kCount], double t) {
  const double at = t * (kCount - 1);
  const size_t below = std::min(static_cast<size_t>(at), kCount - 2);
  const double f = at - static_cast<double>(below);
  const auto mix = [&](uint8_t a, uint8_t b) { return static_cast<uint8_t>(std::lround(a + (b - a) * f)); };
  return Color{mix(points[below].r, points[below + 1].r), mix(points[below].g, points[below + 1].g),
               mix(points[below].b, points[below + 1].b)};
}

// (v - low) / (high - low) in float, as the shader-side formula computes it.
float normalized(float value, const ShowRange& range) {
  return (value - static_cast<float>(range.low)) / (static_cast<float>(range.high) - static_cast<float>(range.low));
}

constexpr Color kLegendBackground{24, 24, 24}, kLegendText{230, 230, 230};
constexpr int kLegendWidth = 180, kMargin = 10;

}  // namespace

std::string number_text(double value, int digits) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

Colormap parse_colormap(const std::string& name) {
  if (name == "viridis") return Colormap::Viridis;
  if (name == "gray" || name == "grey") return Colormap::Gray;
  if (name == "diverging") return Colormap::Diverging;
  throw UsageError("--colormap must be viridis, gray or diverging (got '" + name + "')");
}

Color colormap_color(Colormap colormap, double t) {
  t = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, 1.0);
  switch (colormap) {
    case Colormap::Viridis:
      return interpolate(kViridis, t);
    case Colormap::Diverging:
      return interpolate(kDiverging, t);
    case Colormap::Gray:
      break;
  }
  const uint8_t level = unorm8(static_cast<float>(t));
  return Color{level, level, level};
}

ShowRange parse_show_range(const std::string& text, const std::string& option) {
  const size_t comma = text.find(',');
  ShowRange range;
  try {
    if (comma == std::string::npos) throw std::invalid_argument("no comma");
    size_t used = 0;
    range.low = std::stod(text.substr(0, comma), &used);
    if (used != comma) throw std::invalid_argument("trailing");
    const std::string high = text.substr(comma + 1);
    range.high = std::stod(high, &used);
    if (used != high.size()) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw UsageError(option + " must be LO,HI with two numbers, e.g. " + option + " -1,1 (got '" + text + "')");
  }
  if (!std::isfinite(range.low) || !std::isfinite(range.high) || !(range.low < range.high))
    throw UsageError(option + " " + text + ": LO must be below HI and both finite");
  return range;
}

ShowRange frame_range(const ShowStatistics& statistics) {
  if (statistics.finite == 0) return ShowRange{0, 1};
  if (statistics.max > statistics.min) return ShowRange{statistics.min, statistics.max};
  return ShowRange{statistics.min - 0.5, statistics.max + 0.5};
}

RgbaImage encode_show_frame(const ShowFrame& frame, const ShowRange& range, Colormap colormap) {
  RgbaImage image{frame.width, frame.height, std::vector<uint8_t>(static_cast<size_t>(frame.width) * frame.height * 4)};
  for (size_t pixel = 0; pixel < frame.samples.size(); ++pixel) {
    const ShowSample& sample = frame.samples[pixel];
    uint8_t* out = &image.pixels[pixel * 4];
    out[3] = 255;
    Color special{0, 0, 0};
    bool is_special = true;
    switch (sample.state) {
      case ShowState::Background:
        break;
      case ShowState::NotReached:
        special = kNotReachedColor;
        break;
      case ShowState::NotAssigned:
        special = kNotAssignedColor;
        break;
      case ShowState::Discarded:
        special = kDiscardedColor;
        break;
      case ShowState::Value: {
        is_special = false;
        for (int c = 0; c < frame.type.components; ++c) {
          const float value = sample.value[c];
          if (std::isnan(value)) {
            special = kNanColor;
            is_special = true;
            break;
          }
          if (std::isinf(value) && !is_special) {
            special = value > 0 ? kPositiveInfinityColor : kNegativeInfinityColor;
            is_special = true;
          }
        }
      }
    }
    if (is_special) {
      out[0] = special.r;
      out[1] = special.g;
      out[2] = special.b;
      continue;
    }
    if (frame.type.kind == ShowKind::Bool) {
      const uint8_t level = sample.value[0] != 0.0f ? 255 : 0;
      out[0] = out[1] = out[2] = level;
    } else if (frame.type.kind == ShowKind::Scalar) {
      const Color color = colormap_color(colormap, normalized(sample.value[0], range));
      out[0] = color.r;
      out[1] = color.g;
      out[2] = color.b;
    } else {
      // Components past the vector's size stay 0 (and alpha opaque) for vec2 and vec3.
      for (int c = 0; c < 3; ++c) out[c] = c < frame.type.components ? unorm8(normalized(sample.value[c], range)) : 0;
      if (frame.type.components == 4) out[3] = unorm8(normalized(sample.value[3], range));
    }
  }
  return image;
}

RgbaImage with_legend(const RgbaImage& image, const Legend& legend) {
  // The legend grows to hold its longest name and all its swatches (a map of many causes).
  const int line = Canvas::kGlyphHeight + 6;
  int width = kLegendWidth, content = kMargin * 2 + line * static_cast<int>(legend.lines.size() + legend.swatches.size());
  for (const std::string& text : legend.lines) width = std::max(width, Canvas::text_width(text) + 2 * kMargin);
  for (const auto& swatch : legend.swatches)
    width = std::max(width, Canvas::text_width(swatch.second) + 20 + 2 * kMargin);
  if (legend.bar) content += Canvas::kGlyphHeight + 4 + 120 + 8;
  const int height = std::max({image.height, 280, content});
  Canvas canvas(image.width + width, height, kLegendBackground);
  canvas.paste(0, 0, image.width, image.height, image.pixels);
  const int left = image.width + kMargin;
  int y = kMargin;
  for (const std::string& text : legend.lines) {
    canvas.text(left, y, text, kLegendText);
    y += line;
  }
  if (legend.bar) {
    const int bar_top = y + Canvas::kGlyphHeight + 4, bar_height = 120;
    canvas.text(left + 28, y, number_text(legend.range.high), kLegendText);
    for (int row = 0; row < bar_height; ++row)
      canvas.fill(left, bar_top + row, left + 20, bar_top + row,
                  colormap_color(legend.colormap, 1.0 - static_cast<double>(row) / (bar_height - 1)));
    canvas.text(left + 28, bar_top + bar_height - Canvas::kGlyphHeight, number_text(legend.range.low), kLegendText);
    y = bar_top + bar_height + 8;
  }
  for (const auto& [color, name] : legend.swatches) {
    canvas.fill(left, y, left + 12, y + Canvas::kGlyphHeight, color);
    canvas.text(left + 20, y, name, kLegendText);
    y += line;
  }
  return RgbaImage{canvas.width(), canvas.height(), canvas.pixels()};
}

Legend show_legend(const ShowFrame& frame, const ShowRange& range, Colormap colormap) {
  Legend legend;
  legend.lines.push_back(frame.type.glsl);
  legend.range = range;
  legend.colormap = colormap;
  if (frame.type.kind == ShowKind::Scalar) {
    legend.bar = true;
  } else if (frame.type.kind == ShowKind::Vector) {
    legend.lines.push_back(std::string("xyzw").substr(0, frame.type.components) + " as " +
                           std::string("rgba").substr(0, frame.type.components));
    legend.lines.push_back(number_text(range.low) + " to " + number_text(range.high));
  } else {
    legend.swatches.push_back({Color{255, 255, 255}, "true"});
    legend.swatches.push_back({Color{0, 0, 0}, "false"});
  }
  legend.swatches.push_back({kNanColor, "nan"});
  legend.swatches.push_back({kPositiveInfinityColor, "+inf"});
  legend.swatches.push_back({kNegativeInfinityColor, "-inf"});
  legend.swatches.push_back({kNotReachedColor, "not reached"});
  legend.swatches.push_back({kNotAssignedColor, "not assigned"});
  legend.swatches.push_back({kDiscardedColor, "discarded"});
  return legend;
}

RgbaImage panels(const std::vector<RgbaImage>& images, const std::vector<std::string>& titles, int columns) {
  if (images.empty()) return {};
  columns = std::clamp(columns, 1, static_cast<int>(images.size()));
  const int rows = (static_cast<int>(images.size()) + columns - 1) / columns;
  const int title_height = Canvas::kGlyphHeight + 2 * kMargin;
  int cell_width = 0, cell_height = 0;
  for (const RgbaImage& image : images) {
    cell_width = std::max(cell_width, image.width);
    cell_height = std::max(cell_height, image.height);
  }
  Canvas canvas(cell_width * columns, (cell_height + title_height) * rows, kLegendBackground);
  for (size_t i = 0; i < images.size(); ++i) {
    const int x = static_cast<int>(i % columns) * cell_width;
    const int y = static_cast<int>(i / columns) * (cell_height + title_height);
    canvas.text(x + kMargin, y + kMargin, i < titles.size() ? titles[i] : "", kLegendText);
    canvas.paste(x, y + title_height, images[i].width, images[i].height, images[i].pixels);
  }
  return RgbaImage{canvas.width(), canvas.height(), canvas.pixels()};
}

}  // namespace glint
