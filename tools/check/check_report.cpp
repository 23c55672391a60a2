// Findings to text ("file:line:col: error: [kind] message") and JSON.
#include "tools/check/check_report.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <tuple>

#include "tools/check/expression_span.h"
#include "tools/scene/terminal.h"

namespace glint {

namespace {

// A finite blow-up is a warning: the colour saturates, but nothing is undefined.
bool is_finite_instability(CheckKind kind) {
  return kind == CheckKind::NearSingular || kind == CheckKind::DivisorSignChange;
}

std::string plural(size_t count, const std::string& word) {
  return std::to_string(count) + " " + word + (count == 1 ? "" : "s");
}

// "( 4.0 * NL * NV )" without the parentheses that enclose all of it.
std::string unparenthesized(const std::string& text) {
  if (text.size() < 2 || text.front() != '(' || text.back() != ')') return text;
  int depth = 0;
  for (size_t at = 0; at + 1 < text.size(); ++at) {
    if (text[at] == '(') ++depth;
    if (text[at] == ')' && --depth == 0) return text;  // the first group closes early: "(a) * (b)"
  }
  const size_t begin = text.find_first_not_of(" \t", 1), end = text.find_last_not_of(" \t", text.size() - 2);
  return begin == std::string::npos || end < begin ? text : text.substr(begin, end - begin + 1);
}

}  // namespace

void name_expression(CheckFinding& finding) {
  if (finding.count == 0 || finding.column == 0 || finding.source_line.empty()) return;
  const bool of_normalize = finding.kind == "normalize-zero" || finding.kind == "inversesqrt-domain" ||
                            finding.kind == "near-singular";
  ExpressionSpan span = expression_at(finding.source_line, finding.column);
  if (of_normalize) {
    const ExpressionSpan call = enclosing_call(finding.source_line, finding.column);
    if (call.callee == "normalize" || call.callee == "inversesqrt") span = call;
  }
  finding.expression = span.text;
  if (span.text.empty()) return;
  const std::string& kind = finding.kind;
  if (span.operation == '/' && (kind == "divide-by-zero" || kind == "near-singular" || kind == "divisor-sign-change")) {
    finding.hint = "guard the divisor: " + span.left + " / max(" + unparenthesized(span.right) + ", 1e-4)";
    if (kind == "divisor-sign-change")
      finding.hint += ", which also keeps it from going negative where interpolated normals face away from the eye "
                      "or the light";
  } else if (span.callee == "pow" && kind == "pow-domain") {
    finding.hint = "clamp the base: pow(max(" + span.left + ", 0.0), ...), and keep the exponent > 0";
  } else if (span.callee == "sqrt" && kind == "sqrt-domain") {
    finding.hint = "clamp the argument: sqrt(max(" + span.left + ", 0.0))";
  } else if (span.callee == "log" && kind == "log-domain") {
    finding.hint = "keep the argument positive: log(max(" + span.left + ", 1e-6))";
  } else if ((span.callee == "acos" || span.callee == "asin") && kind == "asin-acos-domain") {
    finding.hint = "clamp the argument: " + span.callee + "(clamp(" + span.left + ", -1.0, 1.0))";
  } else if (span.operation == '-' && kind == "precision-loss") {
    finding.hint = "the difference of two close values cancels and may fall out of range by an ulp: clamp it, "
                   "max(" + span.text + ", 0.0), or reorder the computation";
  }
}

CheckFinding from_static(const StaticFinding& finding) {
  CheckFinding result;
  result.kind = finding.kind;
  result.error = finding.severity == Diagnostic::Severity::Error;
  result.file = finding.file;
  result.line = finding.line;
  result.column = finding.column;
  result.stage = finding.stage;
  result.message = finding.message;
  result.hint = finding.hint;
  return result;
}

CheckFinding from_dynamic(const DynamicFinding& finding, const Program& program, const std::string& scenario) {
  CheckFinding result;
  result.kind = check_kind_name(finding.kind);
  // A stress case is a scene the student never drew: what only it reaches is a warning.
  result.note = finding.kind == CheckKind::PrecisionLoss || finding.kind == CheckKind::Amplification ||
                finding.kind == CheckKind::UlpDeparture;
  result.measure = finding.kind == CheckKind::Amplification  ? finding.condition
                   : finding.kind == CheckKind::UlpDeparture ? finding.departure
                                                             : 0.0;
  result.error = !result.note && !is_finite_instability(finding.kind) && scenario.empty();
  result.file = finding.where.file < program.files.size() ? program.files[finding.where.file] : "";
  result.line = finding.where.line;
  result.column = finding.where.column;
  result.stage = finding.stage;
  result.count = finding.count;
  result.example = finding.example;
  result.message = finding.message;
  result.scenario = scenario;
  switch (finding.kind) {
    case CheckKind::PowDomain: result.hint = "clamp the base first, e.g. pow(max(x, 0.0), y), and keep y > 0"; break;
    case CheckKind::LogDomain: result.hint = "keep the argument positive, e.g. log(max(x, 1e-6))"; break;
    case CheckKind::SqrtDomain: result.hint = "clamp the argument, e.g. sqrt(max(x, 0.0))"; break;
    case CheckKind::InverseSqrtDomain: result.hint = "keep the argument positive, e.g. inversesqrt(max(x, 1e-12))"; break;
    case CheckKind::NormalizeZero:
      result.hint = "the vector can be zero here (e.g. the light on the surface): test its length before normalizing";
      break;
    case CheckKind::AsinAcosDomain: result.hint = "clamp the argument to [-1, 1]: acos(clamp(x, -1.0, 1.0))"; break;
    case CheckKind::AtanZero: result.hint = "test for x == y == 0 before atan(y, x)"; break;
    case CheckKind::DivideByZero:
      result.hint = "the divisor reaches 0 (e.g. N·L or N·V at grazing angles): divide by max(d, 1e-4)";
      break;
    case CheckKind::ModZero: result.hint = "the modulus must not be 0"; break;
    case CheckKind::ClampBounds: result.hint = "swap the bounds: clamp(x, lower, upper) needs lower <= upper"; break;
    case CheckKind::SmoothstepEdges: result.hint = "smoothstep needs edge0 < edge1; for a falling edge use 1.0 - smoothstep(...)"; break;
    case CheckKind::IndexOutOfRange: result.hint = "keep the index within 0 .. size-1"; break;
    case CheckKind::ReadBeforeWrite: result.hint = "initialize the variable where it is declared"; break;
    case CheckKind::StepBudget: result.hint = "make sure every loop ends; raise --step-budget if this much work is intended"; break;
    case CheckKind::NanOrInf: result.hint = "find the operand that overflows or is undefined and guard it"; break;
    case CheckKind::NearSingular:
      result.hint = "keep the operand away from 0, e.g. divide by max(dot(N, V), 1e-4) or normalize only vectors "
                    "you know are not tiny";
      break;
    case CheckKind::DivisorSignChange:
      result.hint = "a dot product used as a divisor goes negative where interpolated normals face away: clamp it, "
                    "e.g. max(dot(N, V), 1e-4)";
      break;
    case CheckKind::PrecisionLoss:
      result.hint = "rewrite the expression to avoid cancellation or a huge intermediate (e.g. guard small "
                    "denominators, compute in a better-scaled form)";
      break;
    case CheckKind::Amplification:
      result.hint = "a large amplification near a zero result (a cancellation) is harmless unless the value is divided "
                    "by or raised to a power later";
      break;
    case CheckKind::UlpDeparture:
      result.hint = "open the pixel in glint debug and compare the line's value with --precision fp64";
      break;
  }
  return result;
}

bool is_statement_measure(const CheckFinding& finding) {
  return finding.kind == check_kind_name(CheckKind::Amplification) ||
         finding.kind == check_kind_name(CheckKind::UlpDeparture);
}

void merge_duplicates(std::vector<CheckFinding>& findings) {
  std::set<std::tuple<std::string, uint32_t, int>> dynamic_reads;
  for (const CheckFinding& finding : findings) {
    if (finding.kind == "read-before-write" && finding.count > 0) {
      dynamic_reads.insert({finding.file, finding.line, static_cast<int>(finding.stage)});
    }
  }
  // What the draw says has no line: its message tells one from another.
  const auto same = [](const CheckFinding& a, const CheckFinding& b) {
    return a.kind == b.kind && a.file == b.file && a.line == b.line && a.stage == b.stage &&
           a.scenario == b.scenario && (a.kind != "draw" || a.message == b.message);
  };
  std::vector<CheckFinding> kept;
  for (CheckFinding& finding : findings) {
    if (finding.kind == "read-before-write" && finding.count == 0 &&
        dynamic_reads.count({finding.file, finding.line, static_cast<int>(finding.stage)}) != 0) {
      continue;
    }
    auto existing = std::find_if(kept.begin(), kept.end(), [&](const CheckFinding& k) { return same(k, finding); });
    if (existing != kept.end()) {
      existing->count += finding.count;
      continue;
    }
    auto in_another_case = std::find_if(kept.begin(), kept.end(), [&](const CheckFinding& k) {
      return !finding.scenario.empty() && k.kind == finding.kind && k.kind != "draw" && k.file == finding.file &&
             k.line == finding.line && k.stage == finding.stage;
    });
    if (in_another_case != kept.end()) {
      std::vector<std::string>& cases = in_another_case->more_scenarios;
      if (std::find(cases.begin(), cases.end(), finding.scenario) == cases.end()) cases.push_back(finding.scenario);
      if (!in_another_case->scenario.empty()) in_another_case->count += finding.count;
      continue;
    }
    kept.push_back(std::move(finding));
  }
  findings = std::move(kept);
}

std::string format_finding(const CheckFinding& finding) {
  const std::string severity = severity_name(finding);
  const std::string message =
      "[" + finding.kind + "] " + (finding.expression.empty() ? "" : "in `" + finding.expression + "`: ") + finding.message;
  std::string out;
  if (finding.file.empty()) {
    out = severity + ": " + message + "\n";
  } else {
    Diagnostic diagnostic;
    diagnostic.severity = finding.error  ? Diagnostic::Severity::Error
                          : finding.note ? Diagnostic::Severity::Note
                                         : Diagnostic::Severity::Warning;
    diagnostic.file = finding.file;
    diagnostic.line = finding.line;
    diagnostic.column = finding.column;
    diagnostic.message = message;
    diagnostic.source_line = finding.source_line;
    out = format_diagnostic(diagnostic);
  }
  std::ostringstream more;
  if (finding.has_stage) {
    more << "  " << stage_name(finding.stage) << " shader";
    std::string cases;
    for (const std::string& name : finding.more_scenarios) cases += ", " + name;
    if (!finding.scenario.empty())
      more << (finding.more_scenarios.empty() ? ", stress case " : ", stress cases ") << finding.scenario << cases;
    if (finding.count > 0) more << ", " << finding.count << (finding.count == 1 ? " invocation" : " invocations");
    if (finding.scenario.empty() && !cases.empty()) more << "; also under stress case" << (finding.more_scenarios.size() == 1 ? " " : "s ") << cases.substr(2);
    more << "\n";
  }
  if (!finding.example.empty()) more << "  e.g. " << finding.example << "\n";
  if (!finding.command.empty()) more << "  open it: " << finding.command << "\n";
  if (!finding.hint.empty()) more << "  hint: " << finding.hint << "\n";
  return out + more.str();
}

const char* severity_name(const CheckFinding& finding) {
  return finding.error ? "error" : finding.note ? "note" : "warning";
}

std::string findings_count_text(size_t errors, size_t warnings, size_t notes) {
  std::string text;
  for (const auto& [count, word] : {std::pair{errors, "error"}, std::pair{warnings, "warning"}, std::pair{notes, "note"}}) {
    if (count > 0) text += (text.empty() ? "" : ", ") + plural(count, word);
  }
  return text.empty() ? "no findings" : text;
}

namespace {

// The precision report's table of statements: amplification by line, then
// the lines where fp32 first departs from fp64.
void format_statements(std::ostream& out, const CheckExtras& extras) {
  bool amplification = false, departure = false;
  for (const CheckFinding& row : extras.statements) {
    const bool amplifies = row.kind == check_kind_name(CheckKind::Amplification);
    if (amplifies && !amplification)
      out << "amplification by line (the relative condition number of its most sensitive op, from the fp64 "
             "shadow):\n";
    if (!amplifies && !departure)
      out << "where fp32 first departs from fp64 by more than " << extras.ulps_threshold
          << " ulps (per invocation, the first line):\n";
    amplification = amplification || amplifies;
    departure = departure || !amplifies;
    const long digits = std::lround(std::log10(std::max(1.0, row.measure)));
    const std::string measure =
        amplifies ? "amplifies input error by " + (digits >= 7 ? std::string("more than 10^7") : "~10^" + std::to_string(digits))
                  : std::to_string(row.count) + " invocations, up to " + std::to_string(std::llround(row.measure)) +
                        " ulps";
    out << "  " << row.file << ":" << row.line << "  " << measure;
    if (!row.expression.empty()) out << "  in `" << row.expression << "`";
    out << (row.scenario.empty() ? "" : "  [" + row.scenario + "]") << "\n";
    if (!row.example.empty()) out << "      " << row.example << "\n";
    if (!row.command.empty()) out << "      " << row.command << "\n";
  }
}

}  // namespace

std::string format_text(const std::vector<CheckFinding>& findings, const CheckExtras& extras,
                        const TextOptions& options) {
  std::ostringstream out;
  for (const CheckFinding& finding : findings) {
    if (options.quiet && !finding.error && (!options.strict || finding.note)) continue;
    out << format_finding(finding) << "\n";
  }
  if (options.quiet) return painted(out.str(), options.colour);
  for (const std::string& line : extras.explain) out << line << "\n";
  if (extras.precision.is_array()) {
    out << "precision report (error against fp64, in 8-bit levels of the final colour):\n";
    std::string last_case;
    for (const nlohmann::json& row : extras.precision) {
      const std::string name = row.value("case", "");
      if (name != last_case) out << "  stress case " << name << ":\n";
      last_case = name;
      char text[200];
      std::snprintf(text, sizeof text, "  %-8s max %7.2f  mean %8.4f  pixels over %g: %6lld  time %8.1f ms%s\n",
                    row["model"].get<std::string>().c_str(), row["max_levels"].get<double>(),
                    row["mean_levels"].get<double>(), row["threshold"].get<double>(),
                    row["pixels_over"].get<long long>(), row["milliseconds"].get<double>(),
                    row.value("stopped", false) ? "  (stopped: step budget)" : "");
      out << (name.empty() ? "" : "  ") << text;
    }
  }
  format_statements(out, extras);
  for (const std::string& note : extras.notes) out << "note: " << note << "\n";
  size_t errors = 0, warnings = 0, notes = 0;
  for (const CheckFinding& finding : findings) (finding.error ? errors : finding.note ? notes : warnings)++;
  out << findings_count_text(errors, warnings, notes) << "\n";
  return painted(out.str(), options.colour);
}

namespace {

nlohmann::json finding_json(const CheckFinding& finding) {
  nlohmann::json item;
  item["kind"] = finding.kind;
  item["severity"] = severity_name(finding);
  item["file"] = finding.file;
  item["line"] = finding.line;
  item["column"] = finding.column;
  item["stage"] = finding.has_stage ? nlohmann::json(stage_name(finding.stage)) : nlohmann::json(nullptr);
  item["count"] = finding.count;
  item["example"] = finding.example;
  item["message"] = finding.message;
  if (!finding.expression.empty()) item["expression"] = finding.expression;
  item["hint"] = finding.hint;
  if (!finding.scenario.empty()) item["case"] = finding.scenario;
  if (!finding.scenario.empty() || !finding.more_scenarios.empty()) {
    nlohmann::json cases = finding.scenario.empty() ? nlohmann::json::array() : nlohmann::json::array({finding.scenario});
    for (const std::string& name : finding.more_scenarios) cases.push_back(name);
    item["cases"] = cases;
  }
  if (finding.invocation.known && finding.invocation.stage == Stage::Fragment) {
    item["pixel"] = {{"x", finding.invocation.pixel.x}, {"y", finding.invocation.pixel.y}};
    item["triangle"] = finding.invocation.triangle;
    item["mesh"] = finding.invocation.mesh;
  } else if (finding.invocation.known) {
    item["vertex"] = finding.invocation.vertex;
    item["mesh"] = finding.invocation.mesh;
  }
  if (!finding.command.empty()) item["command"] = finding.command;
  return item;
}

}  // namespace

nlohmann::json format_json(const std::vector<CheckFinding>& findings, const CheckExtras& extras) {
  nlohmann::json list = nlohmann::json::array();
  for (const CheckFinding& finding : findings) list.push_back(finding_json(finding));
  nlohmann::json root;
  root["findings"] = list;
  if (!extras.statements.empty()) {
    // The table's rows: the condition number, or the ulps, as `measure`.
    nlohmann::json rows = nlohmann::json::array();
    for (const CheckFinding& row : extras.statements) {
      nlohmann::json item = finding_json(row);
      item.erase("severity");
      item["measure"] = row.measure;
      rows.push_back(item);
    }
    root["statements"] = rows;
    root["ulps_threshold"] = extras.ulps_threshold;
  }
  if (!extras.precision.is_null()) root["precision"] = extras.precision;
  if (!extras.explain_json.is_null()) root["explain"] = extras.explain_json;
  if (!extras.notes.empty()) root["notes"] = extras.notes;
  return root;
}

int exit_code_for(const std::vector<CheckFinding>& findings, bool strict) {
  for (const CheckFinding& finding : findings) {
    if (finding.error || (strict && !finding.note)) return 1;
  }
  return 0;
}

}  // namespace glint
