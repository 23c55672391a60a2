#include "tools/grade/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <unistd.h>

namespace glint::grade {

namespace {

std::string escape_html(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string escape_csv(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// Gradescope shows invalid UTF-8 as an error; student text may hold Shift-JIS.
std::string valid_utf8(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    size_t length = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    bool valid = length > 0 && i + length <= text.size();
    for (size_t k = 1; valid && k < length; ++k) valid = (static_cast<unsigned char>(text[i + k]) >> 6) == 2;
    if (valid) {
      out.append(text, i, length);
      i += length;
    } else {
      out += '?';
      ++i;
    }
  }
  return out;
}

// What a check took, under its points: time, memory and output against the limits.
std::string usage_html(const CheckUsage& usage) {
  std::string parts;
  char text[64];
  if (usage.seconds >= 0) {
    std::snprintf(text, sizeof text, "%.2f s", usage.seconds);
    parts += text;
  }
  if (usage.memory_megabytes >= 0) {
    std::snprintf(text, sizeof text, "%s%.0f MiB", parts.empty() ? "" : ", ", usage.memory_megabytes);
    parts += text;
  }
  if (usage.output_kilobytes >= 0) {
    std::snprintf(text, sizeof text, "%s%.1f KiB out%s", parts.empty() ? "" : ", ", usage.output_kilobytes,
                  usage.output_cut ? " (cut)" : "");
    parts += text;
  }
  return parts.empty() ? "" : "<br><small>" + parts + "</small>";
}

}  // namespace

nlohmann::json pixels_to_json(const std::vector<PixelNote>& pixels) {
  nlohmann::json list = nlohmann::json::array();
  for (const PixelNote& pixel : pixels) {
    nlohmann::json entry = {{"scene", pixel.scene}, {"stage", stage_name(pixel.stage)}, {"what", valid_utf8(pixel.what)}};
    if (pixel.vertex >= 0) entry["vertex"] = pixel.vertex;
    else entry["pixel"] = {pixel.x, pixel.y};  // image coordinates, origin top left
    if (!pixel.command.empty()) entry["command"] = valid_utf8(pixel.command);
    list.push_back(entry);
  }
  return list;
}

// What a check took, by the keys of the assignment's [limits] that cap it; unknown values are left out.
nlohmann::json usage_to_json(const CheckUsage& usage) {
  nlohmann::json used = nlohmann::json::object();
  // Divided last, so the numbers print as short as they are (0.6, not 0.6000000000000001).
  auto rounded = [](double value, double per_unit) { return std::round(value * per_unit) / per_unit; };
  if (usage.seconds >= 0) used["seconds"] = rounded(usage.seconds, 1000);
  if (usage.memory_megabytes >= 0) used["memory_mb"] = rounded(usage.memory_megabytes, 1);
  if (usage.output_kilobytes >= 0) used["output_kb"] = rounded(usage.output_kilobytes, 10);
  if (usage.output_cut) used["output_cut"] = true;
  return used;
}

CheckUsage usage_from_json(const nlohmann::json& used) {
  CheckUsage usage;
  usage.seconds = used.value("seconds", -1.0);
  usage.memory_megabytes = used.value("memory_mb", -1.0);
  usage.output_kilobytes = used.value("output_kb", -1.0);
  usage.output_cut = used.value("output_cut", false);
  return usage;
}

nlohmann::json outcome_to_json(const CheckOutcome& outcome) {
  nlohmann::json images = nlohmann::json::array();
  for (const CheckImage& image : outcome.images) images.push_back({{"caption", image.caption}, {"path", image.path}});
  return {{"index", outcome.index},         {"task_id", outcome.task_id}, {"task_name", valid_utf8(outcome.task_name)},
          {"name", valid_utf8(outcome.name)}, {"score", outcome.score},    {"max_score", outcome.max_score},
          {"status", outcome.status},       {"output", valid_utf8(outcome.output)},
          {"visibility", outcome.visibility}, {"images", images}, {"pixels", pixels_to_json(outcome.pixels)},
          {"used", usage_to_json(outcome.usage)}};
}

CheckOutcome outcome_from_json(const nlohmann::json& record) {
  CheckOutcome outcome;
  outcome.index = record.at("index").get<size_t>();
  outcome.task_id = record.at("task_id").get<std::string>();
  outcome.task_name = record.at("task_name").get<std::string>();
  outcome.name = record.at("name").get<std::string>();
  outcome.score = record.at("score").get<double>();
  outcome.max_score = record.at("max_score").get<double>();
  outcome.status = record.at("status").get<std::string>();
  outcome.output = record.at("output").get<std::string>();
  outcome.visibility = record.at("visibility").get<std::string>();
  for (const nlohmann::json& image : record.at("images"))
    outcome.images.push_back({image.at("caption").get<std::string>(), image.at("path").get<std::string>()});
  if (record.contains("pixels"))
    for (const nlohmann::json& entry : record.at("pixels")) {
      PixelNote pixel;
      pixel.scene = entry.at("scene").get<std::string>();
      pixel.stage = entry.at("stage").get<std::string>() == "vertex" ? Stage::Vertex : Stage::Fragment;
      pixel.what = entry.at("what").get<std::string>();
      if (entry.contains("command")) pixel.command = entry.at("command").get<std::string>();
      if (entry.contains("vertex")) pixel.vertex = entry.at("vertex").get<int>();
      if (entry.contains("pixel")) {
        pixel.x = entry.at("pixel").at(0).get<int>();
        pixel.y = entry.at("pixel").at(1).get<int>();
      }
      outcome.pixels.push_back(pixel);
    }
  if (record.contains("used")) outcome.usage = usage_from_json(record.at("used"));
  return outcome;
}

double SubmissionResult::score() const {
  double total = 0;
  for (const CheckOutcome& outcome : outcomes) total += outcome.score;
  return total;
}

double SubmissionResult::task_score(const std::string& task_id) const {
  double total = 0;
  for (const CheckOutcome& outcome : outcomes)
    if (outcome.task_id == task_id) total += outcome.score;
  return total;
}

int SubmissionResult::failed_checks() const {
  int failed = 0;
  for (const CheckOutcome& outcome : outcomes) failed += outcome.status != "passed";
  return failed;
}

double SubmissionResult::max_score() const {
  double total = 0;
  for (const CheckOutcome& outcome : outcomes) total += outcome.max_score;
  return total;
}

nlohmann::json results_json(const Assignment& assignment, const SubmissionResult& result) {
  nlohmann::json tests = nlohmann::json::array();
  for (const CheckOutcome& outcome : result.outcomes) {
    nlohmann::json test = {{"name", valid_utf8(outcome.task_name + ": " + outcome.name)},
                           {"score", outcome.score},
                           {"max_score", outcome.max_score},
                           {"output", valid_utf8(outcome.output)},
                           {"visibility", outcome.visibility},
                           {"status", outcome.status == "passed" ? "passed" : "failed"}};
    nlohmann::json extra = {{"used", usage_to_json(outcome.usage)}};
    if (!outcome.pixels.empty()) extra["pixels"] = pixels_to_json(outcome.pixels);
    test["extra_data"] = extra;
    tests.push_back(test);
  }
  std::string notes = result.graded_at.empty() ? "" : "graded " + result.graded_at + "\n";
  for (const std::string& note : result.notes) notes += valid_utf8(note) + "\n";
  const Limits& limits = assignment.limits;
  const nlohmann::json limits_json = {{"check_seconds", limits.check_seconds},
                                      {"submission_seconds", limits.submission_seconds},
                                      {"memory_mb", limits.memory_megabytes},
                                      {"output_kb", limits.output_kilobytes}};
  // Gradescope documents no top-level max_score (the assignment's points are set on Gradescope): it is extra data.
  return {{"score", result.score()},
          {"output", notes},
          {"visibility", "visible"},
          {"extra_data", {{"max_score", assignment.max_score()}, {"limits", limits_json}}},
          {"tests", tests}};
}

nlohmann::json classroom_result_json(const Assignment& assignment, const SubmissionResult& result) {
  nlohmann::json tests = nlohmann::json::array();
  bool all_passed = true;
  for (const CheckOutcome& outcome : result.outcomes) {
    const bool passed = outcome.status == "passed";
    all_passed = all_passed && passed;
    tests.push_back({{"name", valid_utf8(outcome.task_name + ": " + outcome.name)},
                     {"status", passed ? "pass" : "fail"},
                     {"score", outcome.score},
                     {"message", valid_utf8(outcome.output)}});
  }
  return {{"version", 1}, {"status", all_passed ? "pass" : "fail"}, {"max_score", assignment.max_score()}, {"tests", tests}};
}

std::string report_html(const Assignment& assignment, const SubmissionResult& result) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << escape_html(result.name) << " — "
       << escape_html(assignment.name) << "</title>\n<style>body{font-family:sans-serif;margin:2em}"
       << "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;vertical-align:top}"
       << ".passed{background:#e8f6e8}.failed{background:#fbe9e9}pre{white-space:pre-wrap;margin:0}"
       << "figure{display:inline-block;margin:4px}img{image-rendering:pixelated;width:240px}</style></head><body>\n";
  html << "<h1>" << escape_html(assignment.name) << ": " << escape_html(result.name) << "</h1>\n";
  html << "<p>Score: <b>" << number(result.score()) << " / " << number(assignment.max_score()) << "</b>";
  if (!result.graded_at.empty()) html << " (graded " << escape_html(result.graded_at) << ")";
  html << "</p>\n";
  if (!result.notes.empty()) {
    html << "<ul>";
    for (const std::string& note : result.notes) html << "<li>" << escape_html(valid_utf8(note)) << "</li>";
    html << "</ul>\n";
  }
  html << "<table><tr><th>Task</th><th>Check</th><th>Points</th><th>Feedback</th></tr>\n";
  for (const CheckOutcome& outcome : result.outcomes) {
    const bool passed = outcome.status == "passed";
    html << "<tr class=\"" << (passed ? "passed" : "failed") << "\"><td>" << escape_html(outcome.task_name)
         << "</td><td>" << escape_html(outcome.name) << "</td><td>" << number(outcome.score) << " / "
         << number(outcome.max_score) << usage_html(outcome.usage) << "</td><td><pre>"
         << escape_html(valid_utf8(outcome.output)) << "</pre>";
    for (const CheckImage& image : outcome.images)
      html << "<figure><img src=\"" << escape_html(image.path) << "\" alt=\"" << image.caption
           << "\"><figcaption>" << image.caption << "</figcaption></figure>";
    html << "</td></tr>\n";
  }
  html << "</table></body></html>\n";
  return html.str();
}

std::string summary_csv(const Assignment& assignment, const std::vector<SubmissionResult>& results) {
  std::ostringstream csv;
  csv << "submission,score,max_score";
  for (const Task& task : assignment.tasks) csv << "," << escape_csv(task.id);
  csv << ",failed_checks,graded\n";
  for (const SubmissionResult& result : results) {
    csv << escape_csv(result.name) << "," << number(result.score()) << "," << number(assignment.max_score());
    for (const Task& task : assignment.tasks) csv << "," << number(result.task_score(task.id));
    csv << "," << result.failed_checks() << "," << (result.reused ? "reused" : "now") << "\n";
  }
  return csv.str();
}

namespace {

std::string fixed_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", value);
  return text;
}

// One task's scores as an inline SVG histogram: ten bins of the task's points.
std::string histogram_svg(const std::string& title, const std::vector<double>& scores, double max_score) {
  const int bins = 10, width = 300, height = 172, left = 30, bottom = 30, top = 46;
  std::vector<int> counts(bins, 0);
  double sum = 0;
  for (double score : scores) {
    const double fraction = max_score > 0 ? score / max_score : 0;
    counts[std::clamp(static_cast<int>(fraction * bins), 0, bins - 1)]++;
    sum += score;
  }
  const int most = std::max(1, *std::max_element(counts.begin(), counts.end()));
  std::ostringstream svg;
  const double bar = double(width - left - 10) / bins;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" role=\"img\" aria-label=\"" << escape_html(title) << "\">";
  svg << "<text x=\"" << left << "\" y=\"14\" font-size=\"12\" font-family=\"sans-serif\">" << escape_html(title)
      << "</text><text x=\"" << left << "\" y=\"27\" font-size=\"10\" font-family=\"sans-serif\">mean "
      << fixed_number(scores.empty() ? 0 : sum / double(scores.size())) << " of " << number(max_score) << " points, "
      << scores.size() << " submission" << (scores.size() == 1 ? "" : "s") << "</text>";
  const int plot = height - bottom - top;
  for (int b = 0; b < bins; ++b) {
    const double bar_height = double(plot) * counts[b] / most;
    const double x = left + b * bar;
    svg << "<rect x=\"" << x + 1 << "\" y=\"" << top + plot - bar_height << "\" width=\"" << bar - 2 << "\" height=\""
        << bar_height << "\" fill=\"" << (b >= 9 ? "#3a8f3a" : b >= 6 ? "#c9a227" : "#c0504d") << "\"><title>"
        << b * 10 << "–" << (b + 1) * 10 << "%: " << counts[b] << "</title></rect>";
    if (counts[b] > 0)
      svg << "<text x=\"" << x + bar / 2 << "\" y=\"" << top + plot - bar_height - 2
          << "\" font-size=\"10\" text-anchor=\"middle\" font-family=\"sans-serif\">" << counts[b] << "</text>";
  }
  svg << "<line x1=\"" << left << "\" y1=\"" << top + plot << "\" x2=\"" << width - 10 << "\" y2=\"" << top + plot
      << "\" stroke=\"#333\"/>";
  for (int b = 0; b <= bins; b += 5)
    svg << "<text x=\"" << left + b * bar << "\" y=\"" << top + plot + 14
        << "\" font-size=\"10\" text-anchor=\"middle\" font-family=\"sans-serif\">" << number(max_score * b / bins)
        << "</text>";
  svg << "<text x=\"" << (width + left) / 2 << "\" y=\"" << height - 2
      << "\" font-size=\"10\" text-anchor=\"middle\" font-family=\"sans-serif\">points</text></svg>";
  return svg.str();
}

}  // namespace

std::string class_index_html(const Assignment& assignment, const std::vector<SubmissionResult>& results) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << escape_html(assignment.name)
       << " — class</title>\n<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
       << "td,th{border:1px solid #ccc;padding:4px 8px;text-align:right}td:first-child,th:first-child{text-align:left}"
       << "th{cursor:pointer;background:#f3f3f3;user-select:none}th[data-order=ascending]::after{content:' ▲'}"
       << "th[data-order=descending]::after{content:' ▼'}.full{background:#e8f6e8}.part{background:#fdf6dc}"
       << ".none{background:#fbe9e9}.charts{display:flex;flex-wrap:wrap;gap:1em;margin:1em 0}</style></head><body>\n";
  html << "<h1>" << escape_html(assignment.name) << "</h1>\n<p>" << results.size() << " submission"
       << (results.size() == 1 ? "" : "s") << ", " << number(assignment.max_score()) << " points in all.</p>\n";
  html << "<div class=\"charts\">";
  for (const Task& task : assignment.tasks) {
    std::vector<double> scores;
    for (const SubmissionResult& result : results) scores.push_back(result.task_score(task.id));
    html << histogram_svg(task.name, scores, task.max_score());
  }
  html << "</div>\n<table id=\"scores\"><thead><tr><th>Student</th><th>Total</th>";
  for (const Task& task : assignment.tasks) html << "<th title=\"" << escape_html(task.name) << "\">" << escape_html(task.id) << "</th>";
  html << "<th>Failed checks</th><th>Graded</th></tr></thead><tbody>\n";
  for (const SubmissionResult& result : results) {
    const std::string report = (result.folder.empty() ? "" : result.folder + "/") + "report.html";
    html << "<tr><td><a href=\"" << escape_html(report) << "\">" << escape_html(valid_utf8(result.name)) << "</a></td><td data-value=\""
         << result.score() << "\">" << number(result.score()) << " / " << number(assignment.max_score()) << "</td>";
    for (const Task& task : assignment.tasks) {
      const double score = result.task_score(task.id), most = task.max_score();
      const char* kind = score >= most ? "full" : score > 0 ? "part" : "none";
      html << "<td class=\"" << kind << "\" data-value=\"" << score << "\">" << number(score) << "</td>";
    }
    html << "<td data-value=\"" << result.failed_checks() << "\">" << result.failed_checks() << "</td><td>"
         << (result.reused ? "reused (" + escape_html(result.graded_at) + ")" : "now") << "</td></tr>\n";
  }
  html << "</tbody></table>\n<script>\n"
       << "// Click a column to sort by it; click again to reverse.\n"
       << "document.querySelectorAll('#scores th').forEach((header, column) => {\n"
       << "  header.addEventListener('click', () => {\n"
       << "    const body = document.querySelector('#scores tbody');\n"
       << "    const ascending = header.dataset.order !== 'ascending';\n"
       << "    document.querySelectorAll('#scores th').forEach(other => delete other.dataset.order);\n"
       << "    header.dataset.order = ascending ? 'ascending' : 'descending';\n"
       << "    const key = row => row.cells[column].dataset.value ?? row.cells[column].textContent.trim();\n"
       << "    const rows = Array.from(body.rows).sort((a, b) => {\n"
       << "      const x = key(a), y = key(b), nx = parseFloat(x), ny = parseFloat(y);\n"
       << "      const order = !isNaN(nx) && !isNaN(ny) ? nx - ny : x.localeCompare(y);\n"
       << "      return ascending ? order : -order;\n"
       << "    });\n"
       << "    rows.forEach(row => body.appendChild(row));\n"
       << "  });\n"
       << "});\n</script>\n</body></html>\n";
  return html.str();
}

void write_text_file(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    stream << text;
    if (!stream) throw std::runtime_error("cannot write '" + temporary + "'");
  }
  std::filesystem::rename(temporary, path);
}

}  // namespace glint::grade
