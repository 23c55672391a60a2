#include "tools/show/show_maps.h"

#include <map>

#include "interp/program.h"

namespace glint {

namespace {

uint32_t parse_line(const std::string& text, const std::string& map) {
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos ||
      std::stoul(text) == 0)
    throw UsageError("--map " + map + ":LINE needs the student's line number, e.g. --map " + map + ":12 (got '" + text +
                     "')");
  return static_cast<uint32_t>(std::stoul(text));
}

// A count per fragment through viridis from its smallest to its largest;
// `has_count` says which samples have one, the rest keep `others`' colours.
template <class Count, class Has>
ShowMapImage count_map(const ShowFrame& frame, const std::string& unit, Count count, Has has_count) {
  ShowMapImage map;
  map.unit = unit;
  ShowFrame counted = frame;
  counted.type = ShowType{ShowKind::Scalar, 1, unit};
  for (size_t pixel = 0; pixel < frame.samples.size(); ++pixel) {
    ShowSample& sample = counted.samples[pixel];
    if (!has_count(pixel)) {
      if (sample.state == ShowState::Value) sample.state = ShowState::NotReached;
      continue;
    }
    sample.state = ShowState::Value;
    sample.value[0] = static_cast<float>(count(pixel));
  }
  map.statistics = show_statistics(counted);
  const ShowRange range = frame_range(map.statistics);
  map.image = encode_show_frame(counted, range, Colormap::Viridis);
  map.legend.lines = {unit};
  map.legend.bar = true;
  map.legend.range = range;
  map.legend.swatches = {{kNotReachedColor, "not reached"}, {kDiscardedColor, "discarded"}};
  return map;
}

void paint(RgbaImage& image, size_t pixel, Color color) {
  image.pixels[pixel * 4 + 0] = color.r;
  image.pixels[pixel * 4 + 1] = color.g;
  image.pixels[pixel * 4 + 2] = color.b;
  image.pixels[pixel * 4 + 3] = 255;
}

ShowMapImage branch_map(const ShowFrame& frame, uint32_t line) {
  ShowMapImage map;
  map.unit = "branch";
  map.image = encode_show_frame(frame, ShowRange{0, 1}, Colormap::Viridis);
  uint64_t then_only = 0, else_only = 0, both = 0;
  for (size_t pixel = 0; pixel < frame.samples.size(); ++pixel) {
    const ShowSample& sample = frame.samples[pixel];
    if (sample.state != ShowState::Value) continue;
    const bool taken = sample.value[0] != 0.0f, skipped = sample.value[1] != 0.0f;
    ++map.statistics.fragments;
    if (taken && skipped)
      ++both;
    else if (taken)
      ++then_only;
    else
      ++else_only;
    paint(map.image, pixel, taken && skipped ? kBranchBothColor : taken ? kBranchThenColor : kBranchElseColor);
  }
  map.statistics.not_reached = show_statistics(frame).not_reached;
  map.statistics.discarded = show_statistics(frame).discarded;
  map.legend.lines = {"if at line " + std::to_string(line)};
  map.legend.swatches = {{kBranchThenColor, "true " + std::to_string(then_only)},
                         {kBranchElseColor, "false " + std::to_string(else_only)},
                         {kBranchBothColor, "both " + std::to_string(both)},
                         {kNotReachedColor, "not reached"},
                         {kDiscardedColor, "discarded"}};
  return map;
}

// The colours of --map ub's causes; each gets the next one, in the order
// of the first pixel it is seen at.
constexpr Color kKindColors[] = {{255, 0, 255}, {255, 0, 0},     {0, 128, 255}, {255, 160, 0},
                                 {0, 220, 120}, {200, 120, 255}, {255, 255, 0}, {0, 255, 255}};

const char* non_finite_name(NonFinite value) {
  return value == NonFinite::Nan ? "nan" : value == NonFinite::PositiveInfinity ? "+inf" : "-inf";
}

// What a fragment's first undefined behaviour or non-finite value was, as
// the legend names it: "clamp-bounds at line 12", or "sqrt nan at line 9"
// (the op that produced the first non-finite value); empty for neither.
std::string ub_cause(const ShowSample& sample) {
  const std::string line = sample.hit && sample.hit_line > 0 ? " at line " + std::to_string(sample.hit_line) : "";
  if (sample.hit && sample.hit_kind != CheckKind::NanOrInf) return check_kind_name(sample.hit_kind) + line;
  if (sample.non_finite == NonFinite::None) return "";
  return std::string(op_mnemonic(sample.non_finite_op)) + " " + non_finite_name(sample.non_finite) + line;
}

ShowMapImage ub_map(const ShowFrame& frame) {
  ShowMapImage map;
  map.unit = "undefined behaviour";
  map.image = encode_show_frame(frame, ShowRange{0, 1}, Colormap::Gray);
  std::map<std::string, std::pair<size_t, uint64_t>> causes;  // -> (colour, fragments)
  std::vector<std::string> order;
  for (size_t pixel = 0; pixel < frame.samples.size(); ++pixel) {
    const ShowSample& sample = frame.samples[pixel];
    if (sample.state != ShowState::Value) continue;
    ++map.statistics.fragments;
    paint(map.image, pixel, Color{40, 40, 40});
    if (sample.non_finite == NonFinite::Nan) ++map.statistics.nan;
    if (sample.non_finite == NonFinite::PositiveInfinity) ++map.statistics.positive_infinity;
    if (sample.non_finite == NonFinite::NegativeInfinity) ++map.statistics.negative_infinity;
    const std::string cause = ub_cause(sample);
    if (cause.empty()) continue;
    auto [entry, inserted] = causes.emplace(cause, std::make_pair(order.size(), 0));
    if (inserted) order.push_back(cause);
    ++entry->second.second;
    paint(map.image, pixel, kKindColors[entry->second.first % (sizeof kKindColors / sizeof kKindColors[0])]);
  }
  map.legend.lines = {"first undefined", "behaviour or", "non-finite value"};
  map.legend.swatches.push_back({Color{40, 40, 40}, "none"});
  for (const std::string& cause : order) {
    const auto& [colour, count] = causes[cause];
    map.legend.swatches.push_back(
        {kKindColors[colour % (sizeof kKindColors / sizeof kKindColors[0])], cause + " " + std::to_string(count)});
  }
  map.legend.swatches.push_back({kDiscardedColor, "discarded"});
  return map;
}

}  // namespace

ShowMapRequest parse_show_map(const std::string& text) {
  const size_t colon = text.find(':');
  ShowMapRequest request;
  request.name = text.substr(0, colon);
  const bool needs_line = request.name == "branch" || request.name == "hits";
  if (needs_line) {
    request.line = parse_line(colon == std::string::npos ? "" : text.substr(colon + 1), request.name);
    return request;
  }
  if ((request.name == "ub" || request.name == "cost" || request.name == "overdraw") && colon == std::string::npos)
    return request;
  throw UsageError("--map must be ub, cost, branch:LINE, hits:LINE or overdraw (got '" + text + "')");
}

ShowMapImage draw_show_map(const LoadedScene& loaded, const SceneOptions& scene, const ShowMapRequest& request) {
  if (request.name == "branch") return branch_map(draw_branch_frame(loaded, scene, request.line), request.line);
  if (request.name == "hits") {
    const ShowFrame frame = draw_show_frame(loaded, scene, ShowRequest{"true", request.line});
    return count_map(
        frame, "runs of line " + std::to_string(request.line),
        [&](size_t pixel) { return frame.samples[pixel].executions; },
        [&](size_t pixel) { return frame.samples[pixel].state == ShowState::Value; });
  }
  if (request.name == "ub") return ub_map(draw_watched_frame(loaded, scene, ShowWatch{false, true, false}));
  const bool cost = request.name == "cost";
  const ShowFrame frame = draw_watched_frame(loaded, scene, ShowWatch{cost, false, false});
  if (cost)
    return count_map(
        frame, "steps", [&](size_t pixel) { return frame.samples[pixel].steps; },
        [&](size_t pixel) { return frame.samples[pixel].state == ShowState::Value; });
  return count_map(
      frame, "fragments", [&](size_t pixel) { return frame.fragments[pixel]; },
      [&](size_t pixel) { return frame.fragments[pixel] > 0; });
}

}  // namespace glint
