// The tools the page calls on a pane's drawing: trace, the debugger's
// expressions, check and the comparison with llvmpipe.
#include <filesystem>
#include <regex>
#include <sstream>

#include "runtime/compare.h"
#include "tools/check/check.h"
#include "tools/diff/frame_diff.h"
#include "tools/scene/reference_input.h"
#include "tools/trace/trace_format.h"
#include "tools/trace/trace_report.h"
#include "tools/view/workspace.h"
#include "tools/view/workspace_drawing.h"

namespace glint::view {

namespace {

using nlohmann::json;

// Traces kept per drawing; a class clicking around a frame asks for a few dozen.
constexpr size_t kKeptTraces = 64;
constexpr size_t kKeptDebuggers = 8;

std::string parameter(const std::map<std::string, std::string>& parameters, const std::string& name) {
  const auto found = parameters.find(name);
  return found == parameters.end() ? "" : found->second;
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  while (!text.empty() && (text.front() == '\n' || text.front() == ' ')) text.erase(text.begin());
  return text;
}

// The heat map's colours, computed by the heat map itself on frames made to
// differ by each amount, so the legend can never disagree with the image.
json heat_map_legend() {
  const std::vector<int> differences = {0, 1, 2, 3, 4, 5, 6, 8};
  const int pixels = static_cast<int>(differences.size()) + 2;
  Framebuffer ours, theirs;
  for (Framebuffer* frame : {&ours, &theirs}) {
    frame->width = pixels;
    frame->height = 1;
    frame->color.assign(static_cast<size_t>(pixels) * 4, 0.0f);
    frame->depth.assign(static_cast<size_t>(pixels), 1.0f);
    frame->covered.assign(static_cast<size_t>(pixels), 1);
  }
  for (size_t i = 0; i < differences.size(); ++i) theirs.color[i * 4] = static_cast<float>(differences[i]) / 255.0f;
  theirs.covered[differences.size()] = 0;  // covered by glint only
  ours.covered[differences.size() + 1] = theirs.covered[differences.size() + 1] = 0;  // by neither
  const std::vector<uint8_t> colors = heat_map(ours, theirs);
  auto color = [&](size_t pixel) { return json::array({colors[pixel * 4], colors[pixel * 4 + 1], colors[pixel * 4 + 2]}); };
  json legend = json::array();
  for (size_t i = 0; i < differences.size(); ++i) {
    const std::string label = i + 1 == differences.size() ? ">= " + std::to_string(differences[i]) + "/255"
                              : differences[i] == 0 ? "identical"
                                                    : std::to_string(differences[i]) + "/255";
    legend.push_back(json{{"label", label}, {"difference", differences[i]}, {"color", color(i)}});
  }
  legend.push_back(json{{"label", "covered by one side only"}, {"color", color(differences.size())}});
  legend.push_back(json{{"label", "covered by neither"}, {"color", color(differences.size() + 1)}});
  return legend;
}

// The line the debugger printed last as "LINE\tsource", or 0 at the end.
uint32_t stopped_line(const std::string& printed) {
  static const std::regex line_pattern(R"((^|\n)(\d+)\t)");
  uint32_t line = 0;
  for (std::sregex_iterator it(printed.begin(), printed.end(), line_pattern), end; it != end; ++it) {
    line = static_cast<uint32_t>(std::stoul((*it)[2].str()));
  }
  return line;
}

// Moves the session to `stop` with the debugger's own step and reverse-step,
// which stop where the page's stepping does: at the start of each line's visit.
void move_to_stop(Debugging& debugging, size_t stop) {
  while (debugging.stop < stop && !debugging.finished) {
    debugging.out.str("");
    debugging.session->step(false);
    ++debugging.stop;
    const std::string printed = debugging.out.str();
    debugging.finished = printed.find("shader finished") != std::string::npos;
    debugging.line = debugging.finished ? 0 : stopped_line(printed);
  }
  while (debugging.stop > stop) {
    debugging.out.str("");
    debugging.session->reverse_step(false);
    --debugging.stop;
    debugging.finished = false;
    debugging.line = stopped_line(debugging.out.str());
  }
  debugging.out.str("");
}

json quad_json(const std::string& printed) {
  static const std::regex lane_pattern(R"(^([* ]) lane (\d) pixel \((\d+), (\d+)\)( helper)?: (.*)$)");
  static const std::regex derivative_pattern(R"(^  (dFdx|dFdy) = (.*)$)");
  json lanes = json::array();
  json result = json::object();
  std::istringstream lines(printed);
  std::string line;
  while (std::getline(lines, line)) {
    std::smatch match;
    if (std::regex_match(line, match, lane_pattern)) {
      lanes.push_back(json{{"lane", std::stoi(match[2].str())},
                           {"x", std::stoi(match[3].str())},
                           {"y", std::stoi(match[4].str())},
                           {"helper", match[5].matched},
                           {"traced", match[1].str() == "*"},
                           {"value", match[6].str()}});
    } else if (std::regex_match(line, match, derivative_pattern)) {
      result[match[1].str()] = match[2].str();
    }
  }
  if (lanes.empty()) return json{{"error", trimmed(printed)}};
  result["lanes"] = lanes;
  return result;
}

}  // namespace

std::string Workspace::trace_json(const PaneRequest& pane, const std::map<std::string, std::string>& target) {
  std::lock_guard<std::mutex> lock(mutex_);
  Drawing& drawn = drawing(pane);
  if (!drawn.loaded.ok()) throw RequestError(422, "the shaders do not compile; nothing to trace");
  const std::string vertex = parameter(target, "vertex");
  const std::string key = vertex.empty() ? "pixel " + parameter(target, "x") + "," + parameter(target, "y") + " layer " +
                                               parameter(target, "layer")
                                         : "vertex " + vertex + " mesh " + parameter(target, "mesh");
  const auto cached = drawn.traces.find(key);
  if (cached != drawn.traces.end()) return cached->second;
  TraceResult result;
  try {
    if (!vertex.empty()) {
      if (!whole_number(vertex)) throw RequestError(400, "'vertex' must be a whole number (got '" + vertex + "')");
      result = trace_vertex(drawn.loaded, drawn.options, choose_mesh(drawn.loaded, parameter(target, "mesh")),
                            static_cast<uint32_t>(std::stoul(vertex)));
    } else {
      const ImagePixel pixel =
          parse_image_pixel(parameter(target, "x") + "," + parameter(target, "y"), drawn.options, "x,y");
      result = trace_pixel(drawn.loaded, drawn.options, pixel, parameter(target, "layer"));
    }
  } catch (const UsageError& error) {
    throw RequestError(400, error.what());
  } catch (const ShaderFailure& error) {
    throw RequestError(422, error.what());
  }
  std::string text = format_trace_json(result.pixel.get(), result.reports);
  if (drawn.traces.size() >= kKeptTraces) drawn.traces.clear();
  drawn.traces[key] = text;
  return text;
}

json Workspace::check(const PaneRequest& pane) {
  std::lock_guard<std::mutex> lock(mutex_);
  Drawing& drawn = drawing(pane);
  if (!drawn.checked) {
    try {
      const CheckResult result = run_check(drawn.loaded, drawn.options, CheckOptions{});
      drawn.check = format_json(result.findings, result.extras);
    } catch (const UsageError& error) {
      throw RequestError(400, error.what());
    } catch (const ShaderFailure& error) {
      throw RequestError(422, error.what());
    }
    drawn.checked = true;
  }
  return drawn.check;
}

namespace {

// Compares the drawing with llvmpipe once: glint diff's report and heat map, and llvmpipe's frame.
void compare_with_llvmpipe(Drawing& drawn, const std::string& scratch_folder,
                           const std::function<std::string(const Framebuffer&)>& png) {
  if (drawn.compared) return;
  drawn.compared = true;
  if (!drawn.loaded.ok()) {
    drawn.compare_error = "the shaders do not compile";
    return;
  }
  try {
    FrameDiffOptions options;
    options.frames = 1;
    options.heatmap = scratch_folder + "/heat-map.png";
    const FrameDiff diff = run_frame_diff(drawn.loaded, drawn.options, options, drawn.load_ms);
    drawn.diff = format_frame_diff_json(diff, drawn.options);
    drawn.diff["legend"] = heat_map_legend();
    drawn.heat_map_png = file_bytes(options.heatmap);
    std::filesystem::remove(options.heatmap);
    // glint diff keeps no copy of the driver's frame, so llvmpipe draws it once more.
    std::vector<std::string> warnings;
    const ReferenceFrame frame =
        draw_with_driver(drawn.loaded, "llvmpipe", drawn.options.width, drawn.options.height, warnings);
    drawn.reference_png = png(frame.frame);
  } catch (const std::exception& error) {
    drawn.compare_error = std::string("llvmpipe: ") + error.what();
    drawn.diff = nullptr;
    drawn.heat_map_png.clear();
    drawn.reference_png.clear();
  }
}

}  // namespace

Drawing& Workspace::compared(const PaneRequest& pane) {
  Drawing& drawn = drawing(pane);
  compare_with_llvmpipe(drawn, scratch_->path(), [&](const Framebuffer& frame) {
    return png_bytes(frame.width, frame.height, frame.rgba8());
  });
  if (!drawn.compare_error.empty()) throw RequestError(503, "no comparison: " + drawn.compare_error);
  return drawn;
}

json Workspace::diff(const PaneRequest& pane) {
  std::lock_guard<std::mutex> lock(mutex_);
  return compared(pane).diff;
}

std::string Workspace::reference_png(const PaneRequest& pane) {
  std::lock_guard<std::mutex> lock(mutex_);
  return compared(pane).reference_png;
}

std::string Workspace::heat_map_png(const PaneRequest& pane) {
  std::lock_guard<std::mutex> lock(mutex_);
  return compared(pane).heat_map_png;
}

json Workspace::evaluate(const PaneRequest& pane, const json& request) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!request.is_object()) throw RequestError(400, "POST /api/evaluate takes a JSON object");
  Drawing& drawn = drawing(pane);
  if (!drawn.loaded.ok()) throw RequestError(422, "the shaders do not compile; nothing to evaluate");
  auto number = [&](const char* name, int fallback) {
    if (!request.contains(name)) return fallback;
    const json& value = request[name];
    if (!value.is_number_integer() || value.get<int64_t>() < -1 || value.get<int64_t>() > 1 << 30) {
      throw RequestError(400, std::string("'") + name + "' must be a whole number");
    }
    return value.get<int>();
  };
  Session::Target target;
  target.fragment = !request.contains("vertex");
  if (target.fragment) {
    target.pixel = ImagePixel{number("x", -1), number("y", -1)};
    target.layer = number("layer", -1);
    if (target.pixel.x < 0 || target.pixel.y < 0 || target.pixel.x >= drawn.options.width ||
        target.pixel.y >= drawn.options.height) {
      throw RequestError(400, "'x' and 'y' must name a pixel of the " + drawn.options.size + " image");
    }
  } else {
    target.vertex = static_cast<uint32_t>(std::max(0, number("vertex", 0)));
    target.mesh = static_cast<size_t>(std::max(0, number("mesh", 0)));
    if (target.mesh >= drawn.loaded.scene.meshes.size()) throw RequestError(400, "'mesh' is not a mesh of the scene");
  }
  const int stop = number("stop", 0);
  std::vector<std::string> expressions;
  if (request.contains("expressions")) {
    const json& list = request["expressions"];
    if (!list.is_array() || list.size() > kMaxExpressions) {
      throw RequestError(400, "'expressions' must be a list of at most " + std::to_string(kMaxExpressions));
    }
    for (const json& expression : list) {
      if (!expression.is_string() || expression.get_ref<const std::string&>().size() > kMaxExpressionBytes) {
        throw RequestError(400, "each expression must be a string of at most " + std::to_string(kMaxExpressionBytes) +
                                    " bytes");
      }
      expressions.push_back(expression);
    }
  }
  std::string quad;
  if (request.contains("quad")) {
    if (!request["quad"].is_string() || request["quad"].get_ref<const std::string&>().size() > kMaxExpressionBytes) {
      throw RequestError(400, "'quad' must be an expression");
    }
    quad = request["quad"];
  }

  const std::string key = target.fragment ? "pixel " + std::to_string(target.pixel.x) + "," +
                                                std::to_string(target.pixel.y) + " layer " + std::to_string(target.layer)
                                          : "vertex " + std::to_string(target.vertex) + " mesh " + std::to_string(target.mesh);
  if (drawn.debuggers.size() >= kKeptDebuggers && drawn.debuggers.count(key) == 0) drawn.debuggers.clear();
  std::unique_ptr<Debugging>& debugging = drawn.debuggers[key];
  if (!debugging) {
    auto made = std::make_unique<Debugging>();
    try {
      made->session = std::make_unique<Session>(drawn.loaded, drawn.options, target, made->out);
      made->out.str("");
      made->session->start();
      made->line = stopped_line(made->out.str());
      made->finished = made->out.str().find("shader finished") != std::string::npos;
    } catch (const UsageError& error) {
      drawn.debuggers.erase(key);
      throw RequestError(400, error.what());
    } catch (const ShaderFailure& error) {
      drawn.debuggers.erase(key);
      throw RequestError(422, error.what());
    }
    debugging = std::move(made);
  }
  move_to_stop(*debugging, static_cast<size_t>(std::max(0, stop)));
  json values = json::array();
  for (const std::string& expression : expressions) {
    debugging->out.str("");
    debugging->session->print(expression);
    const std::string printed = trimmed(debugging->out.str());
    const size_t equals = printed.find(" = ");
    if (!printed.empty() && printed[0] == '$' && equals != std::string::npos) {
      values.push_back(json{{"expression", expression}, {"value", printed.substr(equals + 3)}});
    } else {
      values.push_back(json{{"expression", expression}, {"error", printed}});
    }
  }
  json result{{"stop", debugging->stop}, {"finished", debugging->finished}, {"values", values}};
  if (debugging->line != 0) result["line"] = debugging->line;
  if (!quad.empty()) {
    debugging->out.str("");
    debugging->session->quad(quad);
    result["quad"] = quad_json(debugging->out.str());
    result["quad"]["expression"] = quad;
  }
  debugging->out.str("");
  return result;
}

}  // namespace glint::view
