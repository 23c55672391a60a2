// Text and JSON for glint diff --first-divergence.
#include <cmath>
#include <cstdio>

#include "tools/diff/first_divergence.h"
#include "runtime/json_number.h"

namespace glint {

namespace {

std::string float_text(float value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

std::string values_text(const float* values, int components) {
  if (components == 1) return float_text(values[0]);
  std::string text = "(";
  for (int c = 0; c < components; ++c) text += (c ? ", " : "") + float_text(values[c]);
  return text + ")";
}

std::string values_text(const std::vector<float>& values) {
  return values.empty() ? std::string("unavailable") : values_text(values.data(), static_cast<int>(values.size()));
}

nlohmann::json values_json(const float* values, int components) {
  nlohmann::json json = nlohmann::json::array();
  for (int c = 0; c < components; ++c) json.push_back(float_json(values[c]));
  return json;
}

// "its 3rd of 8 executions" for a statement the pixel ran more than once.
std::string execution_text(const ProbeCandidate& candidate) {
  if (candidate.executions <= 1) return {};
  const uint32_t n = candidate.execution;
  const char* suffix = (n % 100 >= 11 && n % 100 <= 13) ? "th" : n % 10 == 1 ? "st" : n % 10 == 2 ? "nd" : n % 10 == 3 ? "rd" : "th";
  return " (its " + std::to_string(n) + suffix + " of " + std::to_string(candidate.executions) + " executions)";
}

std::string source_line(const FirstDivergenceResult& result, uint32_t file_line) {
  if (file_line < result.first_line) return {};
  const size_t index = file_line - result.first_line;
  return index < result.source_lines.size() ? result.source_lines[index] : std::string();
}

nlohmann::json value_json(const FirstDivergenceResult& result, const DivergenceValue& value) {
  const ProbeCandidate& candidate = value.candidate;
  nlohmann::json json = {{"name", candidate.name},
                         {"components", candidate.components},
                         {"glint", values_json(candidate.glint, candidate.components)},
                         {"driver", value.driver.empty() ? nlohmann::json()
                                                         : values_json(value.driver.data(),
                                                                       static_cast<int>(value.driver.size()))}};
  if (candidate.text_line != 0) {
    json["file"] = result.file;
    json["line"] = candidate.where.line;
    json["column"] = candidate.where.column;
    json["source_line"] = source_line(result, candidate.where.line);
    json["execution"] = candidate.execution;
    json["executions"] = candidate.executions;
  }
  return json;
}

void print_statement(std::ostream& out, const FirstDivergenceResult& result, const DivergenceValue& value,
                     const char* label) {
  const ProbeCandidate& candidate = value.candidate;
  out << "  " << label << " " << result.file << ":" << candidate.where.line << ":" << candidate.where.column << ": '"
      << candidate.name << "' = glint " << values_text(candidate.glint, candidate.components) << ", driver "
      << values_text(value.driver) << execution_text(candidate) << "\n";
  const std::string line = source_line(result, candidate.where.line);
  if (line.empty()) return;
  const std::string number = std::to_string(candidate.where.line);
  out << "    " << number << " | " << line << "\n";
  // The caret sits under the statement's column; tabs are kept so it lines up.
  std::string pad;
  for (uint32_t c = 1; c < candidate.text_column && c - 1 < line.size(); ++c) pad += line[c - 1] == '\t' ? '\t' : ' ';
  out << "    " << std::string(number.size(), ' ') << " | " << pad << "^\n";
}

}  // namespace

nlohmann::json first_divergence_json(const FirstDivergenceResult& result) {
  nlohmann::json json = {{"status", result.status}, {"message", result.message}};
  if (result.x < 0) return json;
  json["pixel"] = {{"x", result.x}, {"y", result.y}};
  if (result.status == "failed" || result.status == "not_shaded") return json;
  json["mesh"] = result.mesh;
  json["stage"] = "fragment";
  json["statement"] = result.divergent ? value_json(result, *result.divergent) : nlohmann::json();
  json["previous_agreeing"] = result.previous ? value_json(result, *result.previous) : nlohmann::json();
  nlohmann::json inputs = nlohmann::json::array();
  for (size_t i = 0; i < result.inputs.size(); ++i) {
    nlohmann::json input = value_json(result, result.inputs[i]);
    input["agrees"] = static_cast<bool>(result.inputs_agree[i]);
    inputs.push_back(input);
  }
  json["inputs"] = inputs;
  json["statements"] = result.statements;
  json["probes"] = result.probes;
  json["exhaustive"] = result.exhaustive;
  json["skipped"] = result.skipped;
  return json;
}

void print_first_divergence(std::ostream& out, const FirstDivergenceResult& result) {
  out << "first divergence";
  if (result.x >= 0) out << " at pixel (" << result.x << ", " << result.y << ")";
  if (result.status != "failed" && result.status != "not_shaded" && result.x >= 0)
    out << ", mesh " << result.mesh << ", fragment shader";
  out << ": " << result.message << "\n";
  for (size_t i = 0; i < result.inputs.size(); ++i)
    if (!result.inputs_agree[i])
      out << "  input '" << result.inputs[i].candidate.name << "' differs: glint "
          << values_text(result.inputs[i].candidate.glint, result.inputs[i].candidate.components) << ", driver "
          << values_text(result.inputs[i].driver) << "\n";
  if (result.divergent) print_statement(out, result, *result.divergent, "diverges at");
  if (result.previous) print_statement(out, result, *result.previous, "last agreeing");
  else if (result.divergent) out << "  last agreeing: the shader's inputs (it is the first probed statement)\n";
  if (result.statements > 0 || result.probes > 0)
    out << "  " << result.probes << " driver probes over " << result.statements << " statement values and "
        << result.inputs.size() << " inputs\n";
  if (!result.exhaustive)
    out << "  past the first values compared one by one the search bisected, so an earlier statement may also "
           "differ: raise --divergence-linear-probes to compare them all\n";
  for (const std::string& skipped : result.skipped) out << "  not probed: " << skipped << "\n";
}

}  // namespace glint
