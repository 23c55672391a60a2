#include "tools/grade/vector_check.h"

#include <cmath>
#include <cstdio>

namespace glint::grade {

namespace {

constexpr double kAgreeing = 0.97;         // of the invocations, for a vector to count as right
const double kCosineTolerance = std::cos(1.0 * M_PI / 180.0);  // one degree

glm::dvec3 vector_at(const float* values) { return glm::dvec3(values[0], values[1], values[2]); }

bool same_direction(const glm::dvec3& a, const glm::dvec3& b) {
  const double la = glm::length(a), lb = glm::length(b);
  if (!(la > 1e-12) || !(lb > 1e-12)) return false;
  return glm::dot(a, b) / (la * lb) >= kCosineTolerance;
}

std::string text_of(const glm::dvec3& value) { return vector_text(&value.x, 3); }

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f%%", fraction * 100.0);
  return text;
}

struct Tally {
  size_t compared = 0, agreeing = 0;
  uint32_t example = 0;
  bool has_example = false;
  void count(bool agrees, uint32_t key) {
    ++compared;
    if (agrees) ++agreeing;
    else if (!has_example) {
      example = key;
      has_example = true;
    }
  }
  double fraction() const { return compared ? double(agreeing) / double(compared) : 1.0; }
};

}  // namespace

Verdict judge_vectors(const ReflectionFunction& function, const CallCapture& student, const CallCapture& reference,
                      const std::string& scene, std::vector<PixelNote>& pixels) {
  Verdict verdict;
  const FunctionDefinition& definition = function.definition;
  const bool in_main = definition.name == "main";
  const std::string line = student.call_line ? " line " + std::to_string(student.call_line) : "";
  const std::string call = in_main ? "main computes the colour itself (its variables, as of" + line + ")"
                                   : definition.name + " is called at" + line;
  if (!student.found || student.values.empty()) {
    verdict.text = "main never reaches " + definition.name + " on scene '" + scene + "', so its inputs cannot be compared";
    return verdict;
  }
  std::string parameter_of[256];
  for (size_t p = 0; p < function.roles.size(); ++p) parameter_of[static_cast<unsigned char>(function.roles[p])] = definition.parameters[p].name;
  const std::string& name_n = parameter_of['N'];
  const std::string& name_l = parameter_of['L'];
  const std::string& name_v = parameter_of['V'];
  const std::string& name_c = parameter_of['C'];
  Tally normal, normal_length, light, view, colour;
  size_t eye_convention = 0, camera_convention = 0;
  glm::dvec3 first_view(0.0);
  bool view_varies = false, first = true;
  // Every invocation's values are laid out alike, so each name's place is
  // looked up once, not per pixel.
  constexpr uint32_t kNotRead = CallCapture::kNotRead;
  auto offset_in = [](const CallCapture& capture, const std::string& name) {
    return name.empty() ? kNotRead : capture.offset_of(name);
  };
  const uint32_t reference_n = reference.offset_of("N"), reference_l = reference.offset_of("L"),
                 eye = reference.offset_of("V_eye"), camera = reference.offset_of("V_camera"),
                 reference_c = reference.offset_of("C");
  const bool reference_read = reference_n != kNotRead && reference_l != kNotRead && eye != kNotRead &&
                              camera != kNotRead && reference_c != kNotRead;
  const uint32_t student_c = offset_in(student, name_c), student_n = offset_in(student, name_n),
                 student_l = offset_in(student, name_l), student_v = offset_in(student, name_v);
  for (const uint32_t key : student.values.keys()) {
    const float* values = student.values.find(key);
    const float* expected = reference.values.find(key);
    if (expected == nullptr || !reference_read) continue;
    if (student_c != kNotRead)
      colour.count(glm::length(vector_at(values + student_c) - vector_at(expected + reference_c)) <= 0.01, key);
    if (student_n != kNotRead) {
      const float* n = values + student_n;
      normal.count(same_direction(vector_at(n), vector_at(expected + reference_n)), key);
      normal_length.count(std::abs(glm::length(vector_at(n)) - 1.0) <= 0.005, key);
    }
    if (student_l != kNotRead)
      light.count(same_direction(vector_at(values + student_l), vector_at(expected + reference_l)), key);
    if (student_v != kNotRead) {
      const glm::dvec3 value = vector_at(values + student_v);
      const float* eye_values = expected + eye;
      const float* camera_values = expected + camera;
      const bool is_eye = same_direction(value, vector_at(eye_values)),
                 is_camera = same_direction(value, vector_at(camera_values));
      eye_convention += is_eye;
      camera_convention += is_camera;
      view.count(is_eye || is_camera, key);
      if (first) first_view = value;
      else if (glm::length(value - first_view) > 1e-4) view_varies = true;
      first = false;
    }
  }
  const bool fragments = student.stage == Stage::Fragment;
  const char* where = fragments ? "pixels" : "vertices";
  auto place = [&](uint32_t key) {
    if (!fragments) return "vertex " + std::to_string(key);
    return "pixel (" + std::to_string(key % uint32_t(student.width)) + ", " + std::to_string(key / uint32_t(student.width)) + ")";
  };
  auto note = [&](uint32_t key, const std::string& what) {
    PixelNote pixel;
    pixel.scene = scene;
    pixel.stage = student.stage;
    if (fragments) {
      pixel.x = static_cast<int>(key % uint32_t(student.width));
      pixel.y = static_cast<int>(key / uint32_t(student.width));
    } else {
      pixel.vertex = static_cast<int>(key);
    }
    pixel.what = what;
    pixels.push_back(pixel);
  };
  auto values_at = [&](const CallCapture& capture, uint32_t key, const std::string& name) {
    const float* values = capture.values.find(key);
    const float* value = values ? capture.find(values, name) : nullptr;
    return value ? vector_at(value) : glm::dvec3(std::nan(""));
  };
  std::vector<std::string> problems, fine;
  if (colour.compared && colour.fraction() < kAgreeing) {
    problems.push_back(name_c + " is not the vertex colour (point_color = color) at " + percent(1 - colour.fraction()) +
                       " of the " + where + "; at " + place(colour.example) + ": yours " +
                       text_of(values_at(student, colour.example, name_c)) + ", expected " +
                       text_of(values_at(reference, colour.example, "C")) +
                       " (is the colour already shaded, or darkened, before the reflection model?)");
    note(colour.example, name_c + " differs");
  }
  if (normal.compared) {
    if (normal.fraction() < kAgreeing) {
      problems.push_back(name_n + " points another way than the interpolated normal (normalMatrix * normal) at " +
                         percent(1 - normal.fraction()) + " of the " + where + "; at " + place(normal.example) +
                         ": yours " + text_of(values_at(student, normal.example, name_n)) + ", expected " +
                         text_of(values_at(reference, normal.example, "N")));
      note(normal.example, name_n + " differs");
    } else if (normal_length.fraction() < kAgreeing) {
      problems.push_back(name_n + " is not of unit length at " + percent(1 - normal_length.fraction()) + " of the " +
                         where + " (length " +
                         std::to_string(glm::length(values_at(student, normal_length.example, name_n))).substr(0, 5) +
                         " at " + place(normal_length.example) +
                         "): normalize the interpolated normal again, interpolation shortens it");
      note(normal_length.example, name_n + " not normalized");
    } else {
      fine.push_back(name_n + " is the normalized normal");
    }
  }
  if (light.compared) {
    if (light.fraction() < kAgreeing) {
      problems.push_back(name_l + " does not point to the light (normalize(light_position - p)) at " +
                         percent(1 - light.fraction()) + " of the " + where + "; at " + place(light.example) +
                         ": yours " + text_of(values_at(student, light.example, name_l)) + ", expected " +
                         text_of(values_at(reference, light.example, "L")));
      note(light.example, name_l + " differs");
    } else {
      fine.push_back(name_l + " points to the light");
    }
  }
  if (view.compared) {
    if (view.fraction() < kAgreeing) {
      std::string line = name_v + " is neither normalize(-p) nor normalize(cameraPosition - p) at " +
                         percent(1 - view.fraction()) + " of the " + where + "; at " + place(view.example) + ": yours " +
                         text_of(values_at(student, view.example, name_v)) + ", normalize(-p) " +
                         text_of(values_at(reference, view.example, "V_eye")) + ", normalize(cameraPosition - p) " +
                         text_of(values_at(reference, view.example, "V_camera"));
      if (!view_varies)
        line += "; " + name_v + " is the same everywhere, so it cannot point from each point of the surface to the camera"
                " (a constant, or a camera position transformed by normalMatrix, which fixes it to the object)";
      problems.push_back(line);
      note(view.example, name_v + " differs");
    } else {
      fine.push_back(name_v + (eye_convention >= camera_convention ? " = normalize(-p)" : " = normalize(cameraPosition - p)"));
    }
  } else if (name_v.empty() && !in_main && !definition.globals.empty()) {
    fine.push_back(definition.name + " computes V itself (the reflection check tests it)");
  }
  const size_t compared = std::max({normal.compared, light.compared, view.compared, colour.compared});
  if (compared == 0) {
    verdict.text = "the inputs of " + definition.name + " could not be compared on the scene";
    return verdict;
  }
  if (problems.empty()) {
    verdict.passed = true;
    verdict.fraction = 1;
    verdict.text = "at " + std::to_string(compared) + " " + where + " where " + call + ": ";
    for (size_t i = 0; i < fine.size(); ++i) verdict.text += (i ? ", " : "") + fine[i];
    return verdict;
  }
  verdict.text = "the inputs where " + call + ", compared at " + std::to_string(compared) + " " + where + ":";
  for (const std::string& problem : problems) verdict.text += "\n" + problem;
  if (!fine.empty()) {
    verdict.text += "\n(right: ";
    for (size_t i = 0; i < fine.size(); ++i) verdict.text += (i ? ", " : "") + fine[i];
    verdict.text += ")";
  }
  return verdict;
}

}  // namespace glint::grade
