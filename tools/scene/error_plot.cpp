// The chart of error (log scale) against run time, one labelled marker per
// row, drawn into an RGBA image (tools/scene/canvas.h).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "tools/scene/error_plot.h"
#include "tools/scene/canvas.h"

namespace glint {

namespace {

constexpr int kWidth = 720, kHeight = 440;
constexpr int kLeft = 80, kRight = 170, kTop = 40, kBottom = 60;  // margins around the plot area
constexpr Color kBlack{0, 0, 0}, kGrey{200, 200, 200}, kWhite{255, 255, 255};
constexpr Color kMarkerColors[] = {{214, 39, 40}, {31, 119, 180}, {44, 160, 44}, {148, 103, 189}, {255, 127, 14},
                                   {140, 86, 75}};

std::string tick_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// A round step giving about five ticks over [0, span].
double tick_step(double span) {
  const double raw = span / 5.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double multiple : {1.0, 2.0, 5.0})
    if (raw <= multiple * decade) return multiple * decade;
  return 10.0 * decade;
}

}  // namespace

std::vector<uint8_t> draw_error_plot(const std::vector<PlotPoint>& points, const std::string& title,
                                     const std::string& x_label, const std::string& y_label, int& width, int& height) {
  // Many points (a report of every stress case) get the height their labels need.
  width = kWidth;
  height = std::max(kHeight, kTop + kBottom + 14 * static_cast<int>(points.size()));
  Canvas canvas(width, height, kWhite);
  const int plot_left = kLeft, plot_right = kWidth - kRight, plot_top = kTop, plot_bottom = height - kBottom;

  // Errors of zero (the fp64 reference against itself) sit on the floor of the log axis.
  constexpr double kErrorFloor = 1e-6;
  double largest_time = 0, smallest_error = 1e300, largest_error = kErrorFloor;
  for (const PlotPoint& point : points) {
    largest_time = std::max(largest_time, point.time_ms);
    smallest_error = std::min(smallest_error, std::max(point.error, kErrorFloor));
    largest_error = std::max(largest_error, point.error);
  }
  if (largest_time <= 0) largest_time = 1;
  const double x_step = tick_step(largest_time * 1.1);
  const double x_max = std::ceil(largest_time * 1.1 / x_step) * x_step;
  const int decade_low = static_cast<int>(std::floor(std::log10(std::min(smallest_error, largest_error))));
  int decade_high = static_cast<int>(std::ceil(std::log10(largest_error)));
  if (decade_high <= decade_low) decade_high = decade_low + 1;

  auto x_of = [&](double time) {
    return plot_left + static_cast<int>(std::lround((plot_right - plot_left) * time / x_max));
  };
  auto y_of = [&](double error) {
    const double decades = std::log10(std::max(error, kErrorFloor)) - decade_low;
    return plot_bottom - static_cast<int>(std::lround((plot_bottom - plot_top) * decades / (decade_high - decade_low)));
  };

  // Grid and ticks first, so the axes and markers are drawn over them.
  for (int decade = decade_low; decade <= decade_high; ++decade) {
    const int y = y_of(std::pow(10.0, decade));
    canvas.fill(plot_left + 1, y, plot_right, y, kGrey);
    canvas.fill(plot_left - 6, y, plot_left - 1, y, kBlack);
    const std::string label = "1e" + std::to_string(decade);
    canvas.text(plot_left - 10 - Canvas::text_width(label), y - 5, label, kBlack);
  }
  for (double tick = 0; tick <= x_max + x_step / 2; tick += x_step) {
    const int x = x_of(tick);
    canvas.fill(x, plot_top, x, plot_bottom - 1, kGrey);
    canvas.fill(x, plot_bottom + 1, x, plot_bottom + 6, kBlack);
    const std::string label = tick_text(tick);
    canvas.text(x - Canvas::text_width(label) / 2, plot_bottom + 10, label, kBlack);
  }
  canvas.fill(plot_left, plot_top, plot_left, plot_bottom, kBlack);
  canvas.fill(plot_left, plot_bottom, plot_right, plot_bottom, kBlack);
  canvas.text(plot_left, 10, title, kBlack);
  canvas.text(plot_left, plot_top - 14, y_label, kBlack);
  canvas.text((plot_left + plot_right - Canvas::text_width(x_label)) / 2, height - 22, x_label, kBlack);

  const auto color_of = [](size_t i) { return kMarkerColors[i % (sizeof kMarkerColors / sizeof kMarkerColors[0])]; };
  for (size_t i = 0; i < points.size(); ++i) {
    const int x = x_of(points[i].time_ms), y = y_of(points[i].error);
    canvas.fill(x - 4, y - 4, x + 4, y + 4, kBlack);
    canvas.fill(x - 3, y - 3, x + 3, y + 3, color_of(i));
  }
  // Labels after every marker, each moved down below any label it would
  // cover, so that rows measured at the same spot all stay readable.
  struct Box {
    int left, top, right, bottom;
  };
  std::vector<Box> placed;
  for (size_t i = 0; i < points.size(); ++i) {
    const int x = x_of(points[i].time_ms), y = y_of(points[i].error);
    Box box{x + 8, y - 12, x + 8 + Canvas::text_width(points[i].label), y - 1};
    for (bool moved = true; moved;) {
      moved = false;
      for (const Box& other : placed)
        if (box.left <= other.right && other.left <= box.right && box.top <= other.bottom && other.top <= box.bottom) {
          box.bottom += other.bottom + 1 - box.top;
          box.top = other.bottom + 1;
          moved = true;
        }
    }
    placed.push_back(box);
    canvas.fill(box.left, box.top, box.right, box.bottom, kWhite);
    canvas.text(box.left + 1, box.top + 1, points[i].label, color_of(i));
  }
  return canvas.pixels();
}

}  // namespace glint
