#include "tools/scene/lecture_options.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "tools/scene/scene_input.h"

namespace glint {

namespace {

// "X,Y,Z", each a finite number.
glm::vec3 parse_vector(const std::string& text, const std::string& option) {
  std::vector<float> parts;
  size_t start = 0;
  while (start <= text.size()) {
    size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    const double value = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(value) || std::fabs(value) > 1e6)
      throw UsageError(option + " must be X,Y,Z in world units, e.g. " + option + " -5,3,5 (got '" + text + "')");
    parts.push_back(static_cast<float>(value));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (parts.size() != 3)
    throw UsageError(option + " must be X,Y,Z in world units, e.g. " + option + " -5,3,5 (got '" + text + "')");
  return {parts[0], parts[1], parts[2]};
}

// "torus_knot[:TUBULAR,RADIAL]" or "sphere[:WIDTH,HEIGHT]".
void parse_geometry(const std::string& text, LectureVariation& variation) {
  const std::string usage = "--geometry must be torus_knot[:TUBULAR,RADIAL] or sphere[:WIDTH,HEIGHT], e.g. "
                            "--geometry sphere:8,6 (got '" + text + "')";
  const size_t colon = text.find(':');
  variation.geometry = text.substr(0, colon);
  if (variation.geometry != "torus_knot" && variation.geometry != "sphere") throw UsageError(usage);
  if (colon == std::string::npos) return;
  const std::string counts = text.substr(colon + 1);
  const size_t comma = counts.find(',');
  if (comma == std::string::npos) throw UsageError(usage);
  // Counts as three.js takes them: a sphere has at least 3 by 2 segments, as r92's SphereGeometry clamps.
  auto count = [&](const std::string& part) {
    if (part.empty() || part.size() > 4 || part.find_first_not_of("0123456789") != std::string::npos ||
        std::stol(part) == 0)
      throw UsageError(usage);
    return static_cast<double>(std::stol(part));
  };
  const bool sphere = variation.geometry == "sphere";
  const double first = count(counts.substr(0, comma)), second = count(counts.substr(comma + 1));
  (sphere ? variation.width_segments : variation.tubular_segments) = first;
  (sphere ? variation.height_segments : variation.radial_segments) = second;
}

}  // namespace

void parse_lecture_variation(SceneOptions& options) {
  LectureVariation variation;
  if (!options.light_position.empty()) variation.light_position = parse_vector(options.light_position, "--light-position");
  if (!options.camera_position.empty())
    variation.camera_position = parse_vector(options.camera_position, "--camera-position");
  if (!options.geometry.empty()) parse_geometry(options.geometry, variation);
  options.lecture = variation;
}

std::string spell_vector(glm::vec3 value) {
  char text[100];
  std::snprintf(text, sizeof text, "%.9g,%.9g,%.9g", value.x, value.y, value.z);
  return text;
}

std::string spell_geometry(const LectureVariation& variation) {
  const LectureVariation lecture;
  auto whole = [](double value) { return std::to_string(static_cast<long>(value)); };
  if (variation.geometry == "sphere")
    return "sphere:" + whole(variation.width_segments) + "," + whole(variation.height_segments);
  if (variation.tubular_segments == lecture.tubular_segments && variation.radial_segments == lecture.radial_segments)
    return "";
  return "torus_knot:" + whole(variation.tubular_segments) + "," + whole(variation.radial_segments);
}

}  // namespace glint
