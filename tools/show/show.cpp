#include "tools/show/show.h"

#include <cmath>

#include "tools/show/show_maps.h"

namespace glint {

ShowResult run_show(const LoadedScene& loaded, const SceneOptions& scene, const ShowOptions& options) {
  if (options.stage != "fragment" && options.stage != "vertex")
    throw UsageError("--stage must be fragment or vertex (got '" + options.stage + "')");
  const Stage stage = options.stage == "vertex" ? Stage::Vertex : Stage::Fragment;
  const Colormap colormap = parse_colormap(options.colormap);
  const bool range_given = !options.range.empty();
  const ShowRange given = range_given ? parse_show_range(options.range, "--range") : ShowRange{};
  for (const std::string& map : options.maps) parse_show_map(map);  // bad usage before any drawing

  ShowResult result;
  std::vector<RgbaImage> images;
  std::vector<std::string> titles;
  for (const std::string& expression : options.expressions) {
    const ShowFrame frame = draw_show_frame(loaded, scene, ShowRequest{expression, options.line, stage});
    ShowPanel panel;
    panel.title = expression;
    panel.type = frame.type.glsl;
    panel.statistics = show_statistics(frame);
    panel.notes = frame.notes;
    panel.range = range_given ? given : frame_range(panel.statistics);
    RgbaImage image = encode_show_frame(frame, panel.range, colormap);
    if (!options.no_legend) image = with_legend(image, show_legend(frame, panel.range, colormap));
    images.push_back(std::move(image));
    titles.push_back(expression);
    result.panels.push_back(panel);
  }
  for (const std::string& text : options.maps) {
    const ShowMapImage map = draw_show_map(loaded, scene, parse_show_map(text));
    ShowPanel panel;
    panel.title = "map " + text;
    panel.type = map.unit;
    panel.statistics = map.statistics;
    panel.range = map.legend.range;
    images.push_back(options.no_legend ? map.image : with_legend(map.image, map.legend));
    titles.push_back(panel.title);
    result.panels.push_back(panel);
  }
  if (images.size() == 1 && !options.grid) {
    result.image = std::move(images.front());
  } else {
    const int columns = options.grid ? static_cast<int>(std::ceil(std::sqrt(static_cast<double>(images.size()))))
                                     : static_cast<int>(images.size());
    result.image = panels(images, titles, columns);
  }
  return result;
}

std::string show_summary(const ShowResult& result) {
  std::string text;
  for (const ShowPanel& panel : result.panels) {
    const ShowStatistics& s = panel.statistics;
    text += panel.title + ": " + panel.type + " over " + std::to_string(s.fragments) + " fragments";
    // Maps of kinds (branch, ub) and frames of nothing but NaN and Inf have no finite range.
    if (s.finite > 0)
      text += ", min " + number_text(s.min, 6) + ", max " + number_text(s.max, 6) + ", mean " + number_text(s.mean, 6) +
              "; shown over " + number_text(panel.range.low, 6) + " to " + number_text(panel.range.high, 6);
    text += "; " + std::to_string(s.nan) + " NaN, " + std::to_string(s.positive_infinity) + " +Inf, " +
            std::to_string(s.negative_infinity) + " -Inf";
    if (s.not_reached > 0) text += ", " + std::to_string(s.not_reached) + " never reached (grey)";
    if (s.not_assigned > 0)
      text += ", " + std::to_string(s.not_assigned) + " read a variable not assigned on their path (light grey)";
    if (s.discarded > 0) text += ", " + std::to_string(s.discarded) + " discarded (orange)";
    text += "\n";
    for (const std::string& note : panel.notes) text += "  note: " + note + "\n";
  }
  return text;
}

nlohmann::json show_json(const ShowResult& result) {
  nlohmann::json panels = nlohmann::json::array();
  for (const ShowPanel& panel : result.panels) {
    const ShowStatistics& s = panel.statistics;
    nlohmann::json entry = {{"expression", panel.title},
                            {"type", panel.type},
                            {"fragments", s.fragments},
                            {"nan", s.nan},
                            {"positive_infinity", s.positive_infinity},
                            {"negative_infinity", s.negative_infinity},
                            {"inf", s.positive_infinity + s.negative_infinity},
                            {"not_reached", s.not_reached},
                            {"not_assigned", s.not_assigned},
                            {"discarded", s.discarded},
                            {"range", {panel.range.low, panel.range.high}},
                            {"notes", panel.notes}};
    // With no finite value there is no min, max or mean to give.
    entry["min"] = s.finite > 0 ? nlohmann::json(s.min) : nlohmann::json(nullptr);
    entry["max"] = s.finite > 0 ? nlohmann::json(s.max) : nlohmann::json(nullptr);
    entry["mean"] = s.finite > 0 ? nlohmann::json(s.mean) : nlohmann::json(nullptr);
    panels.push_back(entry);
  }
  return nlohmann::json{{"panels", panels}};
}

}  // namespace glint
