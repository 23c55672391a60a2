// The page's whole-frame views: glint render --show and --map over a pane,
// through tools/show, as the command draws them.
#include <map>
#include <string>

#include "tools/show/show.h"
#include "tools/show/show_probe.h"
#include "tools/view/workspace.h"
#include "tools/view/workspace_drawing.h"

namespace glint::view {

using nlohmann::json;

namespace {

constexpr size_t kMaxShownPerDrawing = 16;

std::string parameter(const std::map<std::string, std::string>& query, const std::string& name) {
  auto found = query.find(name);
  return found == query.end() ? std::string() : found->second;
}

}  // namespace

const std::pair<json, std::string>& Workspace::shown(const PaneRequest& pane, const std::map<std::string, std::string>& query) {
  Drawing& drawn = drawing(pane);
  if (!drawn.loaded.ok()) throw RequestError(422, "the shaders do not compile; there is nothing to show");
  ShowOptions options;
  const std::string expression = parameter(query, "expr"), map = parameter(query, "map");
  if (expression.empty() == map.empty()) throw RequestError(400, "give expr=EXPR or map=NAME, one of them");
  if (expression.size() > kMaxExpressionBytes || map.size() > 100)
    throw RequestError(413, "the expression is longer than glint view takes");
  if (!expression.empty()) options.expressions.push_back(expression);
  if (!map.empty()) options.maps.push_back(map);
  const std::string at = parameter(query, "at");
  if (!at.empty()) {
    if (!whole_number(at, 6)) throw RequestError(400, "at must be a line number (got '" + at + "')");
    options.line = static_cast<uint32_t>(std::stoul(at));
  }
  options.range = parameter(query, "range");
  if (const std::string colormap = parameter(query, "colormap"); !colormap.empty()) options.colormap = colormap;
  options.no_legend = parameter(query, "legend") == "0";

  const std::string key = expression + '\n' + map + '\n' + at + '\n' + options.range + '\n' + options.colormap +
                          '\n' + (options.no_legend ? "0" : "1");
  auto found = drawn.shows.find(key);
  if (found == drawn.shows.end()) {
    if (drawn.shows.size() >= kMaxShownPerDrawing) drawn.shows.clear();
    ShowResult result;
    try {
      result = run_show(drawn.loaded, drawn.options, options);
    } catch (const ShowExpressionError& error) {
      throw RequestError(400, error.what());
    } catch (const UsageError& error) {
      throw RequestError(400, error.what());
    } catch (const ShaderFailure& error) {
      throw RequestError(422, error.what());
    }
    json statistics = show_json(result);
    statistics["summary"] = show_summary(result);
    found = drawn.shows.emplace(key, std::make_pair(statistics, png_bytes(result.image.width, result.image.height,
                                                                           result.image.pixels))).first;
  }
  return found->second;
}

json Workspace::show(const PaneRequest& pane, const std::map<std::string, std::string>& query) {
  std::lock_guard<std::mutex> lock(mutex_);
  return shown(pane, query).first;
}

std::string Workspace::show_png(const PaneRequest& pane, const std::map<std::string, std::string>& query) {
  std::lock_guard<std::mutex> lock(mutex_);
  return shown(pane, query).second;
}

}  // namespace glint::view
