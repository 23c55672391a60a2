// The adapter's message handling, threads, stack frames and movement.
#include "tools/dap/adapter.h"

#include <algorithm>

#include "tools/invocation/invocation.h"
#include "tools/scene/access_token.h"

namespace glint {

using nlohmann::json;

namespace {

// The arguments of a request, an empty object when it has none.
const json& arguments_of(const json& request) {
  static const json none = json::object();
  const auto found = request.find("arguments");
  if (found == request.end() || found->is_null()) return none;
  if (!found->is_object()) throw RequestError("the request's arguments must be an object");
  return *found;
}

// The exception filters beyond "nan": one per undefined behaviour glint check detects (GLSL ES 1.00 §8
// domains, §5.9 division, §4.1.9 indexing, reads of locals never written), named as glint check names them.
struct UndefinedFilter {
  CheckKind kind;
  const char* label;
};
constexpr UndefinedFilter kUndefinedFilters[] = {
    {CheckKind::PowDomain, "pow(x, y) with x < 0, or x = 0 and y <= 0"},
    {CheckKind::LogDomain, "log or log2 of x <= 0"},
    {CheckKind::SqrtDomain, "sqrt of x < 0"},
    {CheckKind::InverseSqrtDomain, "inversesqrt of x <= 0"},
    {CheckKind::AsinAcosDomain, "asin or acos outside [-1, 1]"},
    {CheckKind::AtanZero, "atan(0, 0)"},
    {CheckKind::DivideByZero, "division by zero"},
    {CheckKind::ModZero, "mod(x, 0)"},
    {CheckKind::NormalizeZero, "normalize of a zero vector"},
    {CheckKind::ClampBounds, "clamp with min > max"},
    {CheckKind::SmoothstepEdges, "smoothstep with edge0 >= edge1"},
    {CheckKind::IndexOutOfRange, "an index out of range"},
    {CheckKind::ReadBeforeWrite, "a read of a variable not yet written"},
};

const char* undefined_label(CheckKind kind) {
  for (const UndefinedFilter& filter : kUndefinedFilters) {
    if (filter.kind == kind) return filter.label;
  }
  return check_kind_name(kind);
}

int thread_id_of(const json& arguments) {
  const auto found = arguments.find("threadId");
  if (found == arguments.end()) return 0;
  if (!found->is_number_integer()) throw RequestError("threadId must be a whole number");
  return found->get<int>();
}

}  // namespace

DebugAdapter::DebugAdapter(Sink sink, std::string required_token)
    : sink_(std::move(sink)), required_token_(std::move(required_token)) {}
DebugAdapter::~DebugAdapter() = default;

void DebugAdapter::receive(const std::string& text) {
  json request;
  try {
    request = json::parse(text);
  } catch (const json::parse_error& error) {
    refuse(std::string("the message is not JSON: ") + error.what());
    return;
  }
  if (!request.is_object() || request.value("type", json()) != "request" || !request.contains("command") ||
      !request["command"].is_string() || !request.contains("seq") || !request["seq"].is_number_integer()) {
    // A response needs the request's seq and command; give what there is.
    json stand_in = json::object();
    if (request.is_object()) {
      if (request.contains("seq") && request["seq"].is_number_integer()) stand_in["seq"] = request["seq"];
      if (request.contains("command") && request["command"].is_string()) stand_in["command"] = request["command"];
    }
    respond(stand_in, false, json::object(),
            "not a request: a DAP request is an object with \"type\": \"request\", a whole-number \"seq\" and a "
            "\"command\" string");
    return;
  }
  answer(request);
}

void DebugAdapter::refuse(const std::string& why) { respond(json::object(), false, json::object(), why); }

void DebugAdapter::respond(const json& request, bool success, const json& body, const std::string& message) {
  json response = {{"seq", sequence_++},
                   {"type", "response"},
                   {"request_seq", request.value("seq", 0)},
                   {"command", request.value("command", std::string())},
                   {"success", success}};
  if (!success) {
    response["message"] = message;
    response["body"] = {{"error", {{"id", 1}, {"format", message}, {"showUser", true}}}};
  } else if (!body.is_null()) {
    response["body"] = body;
  }
  sink_(response);
}

void DebugAdapter::event(const std::string& name, const json& body) {
  json message = {{"seq", sequence_++}, {"type", "event"}, {"event", name}};
  if (!body.is_null()) message["body"] = body;
  sink_(message);
}

void DebugAdapter::output(const std::string& category, const std::string& text, const json& extra) {
  json body = extra;
  body["category"] = category;
  body["output"] = text.empty() || text.back() == '\n' ? text : text + "\n";
  event("output", body);
}

void DebugAdapter::answer(const json& request) {
  const std::string command = request["command"].get<std::string>();
  if (!required_token_.empty() && !admitted_ && command != "initialize" && command != "disconnect") {
    const json* arguments = request.contains("arguments") && request["arguments"].is_object() ? &request["arguments"] : nullptr;
    const bool given = arguments != nullptr && arguments->contains("token") && (*arguments)["token"].is_string();
    if (command != "launch" || !given || !same_token((*arguments)["token"].get<std::string>(), required_token_)) {
      respond(request, false, json::object(),
              "this glint dap serves a port that anyone on this machine can reach: give the launch request the "
              "token glint dap printed, as \"token\" in the launch configuration");
      return;
    }
    admitted_ = true;
  }
  try {
    const json& arguments = arguments_of(request);
    static const std::vector<std::string> movements = {"next",     "stepIn",          "stepOut", "continue",
                                                       "stepBack", "reverseContinue", "goto",    "restart"};
    if (std::find(movements.begin(), movements.end(), command) != movements.end()) {
      session();
      if (command == "goto" || command == "restart") throw RequestError("'" + command + "' is not supported");
      // The response comes first; the stopped event that follows says where execution went.
      respond(request, true, command == "continue" ? json{{"allThreadsContinued", true}} : json::object());
      move(command, arguments);
      return;
    }
    json body = json::object();
    if (command == "initialize") {
      body = initialize(arguments);
    } else if (command == "launch") {
      body = launch(arguments);
      respond(request, true, body);
      // Breakpoints can be bound now that the shaders are known.
      event("initialized", json::object());
      return;
    } else if (command == "attach") {
      throw RequestError("glint dap launches its shader itself: use a \"launch\" configuration");
    } else if (command == "setBreakpoints") {
      body = set_breakpoints(arguments);
    } else if (command == "setExceptionBreakpoints") {
      body = set_exception_breakpoints(arguments);
    } else if (command == "setFunctionBreakpoints") {
      body = {{"breakpoints", json::array()}};
    } else if (command == "configurationDone") {
      session();
      respond(request, true, json::object());
      configuration_done();
      return;
    } else if (command == "threads") {
      body = threads();
    } else if (command == "stackTrace") {
      body = stack_trace(arguments);
    } else if (command == "scopes") {
      body = scopes(arguments);
    } else if (command == "variables") {
      body = variables(arguments);
    } else if (command == "evaluate") {
      body = evaluate(arguments);
    } else if (command == "setVariable") {
      body = set_variable(arguments);
    } else if (command == "loadedSources") {
      body = loaded_sources();
    } else if (command == "source") {
      body = source(arguments);
    } else if (command == "pause") {
      // Nothing runs between requests: every movement has stopped before its response.
    } else if (command == "disconnect" || command == "terminate") {
      ended_ = true;
      respond(request, true, json::object());
      if (command == "terminate") event("terminated", json::object());
      return;
    } else {
      throw RequestError("unknown request '" + command + "'");
    }
    respond(request, true, body);
  } catch (const RequestError& error) {
    respond(request, false, json::object(), error.what());
  } catch (const json::exception& error) {
    respond(request, false, json::object(), std::string("a malformed argument: ") + error.what());
  } catch (const std::exception& error) {
    respond(request, false, json::object(), error.what());
  }
}

json DebugAdapter::initialize(const json& arguments) {
  json filters = json::array();
  filters.push_back({{"filter", "nan"},
                     {"label", "NaN or Inf produced"},
                     {"description", "Stop after a statement that writes NaN or Inf"},
                     {"default", false}});
  for (const UndefinedFilter& filter : kUndefinedFilters) {
    filters.push_back({{"filter", check_kind_name(filter.kind)},
                       {"label", std::string("Undefined: ") + filter.label},
                       {"description", "Stop after a statement that does what GLSL leaves undefined"},
                       {"default", false}});
  }
  return {{"supportsConfigurationDoneRequest", true},
          {"supportsConditionalBreakpoints", true},
          {"supportsHitConditionalBreakpoints", true},
          {"supportsLogPoints", true},
          {"supportsStepBack", true},
          {"supportsSetVariable", true},
          {"supportsEvaluateForHovers", true},
          {"supportsLoadedSourcesRequest", true},
          {"supportsTerminateRequest", true},
          {"exceptionBreakpointFilters", filters}};
}

json DebugAdapter::set_exception_breakpoints(const json& arguments) {
  const json filters = arguments.value("filters", json::array());
  if (!filters.is_array()) throw RequestError("'filters' must be an array of filter names");
  bool nan = false;
  std::vector<CheckKind> undefined;
  json result = json::array();
  for (const json& filter : filters) {
    if (!filter.is_string()) throw RequestError("'filters' must be an array of filter names");
    const std::string name = filter.get<std::string>();
    bool known = name == "nan";
    nan = nan || known;
    for (const UndefinedFilter& candidate : kUndefinedFilters) {
      if (name != check_kind_name(candidate.kind)) continue;
      undefined.push_back(candidate.kind);
      known = true;
    }
    json answer = {{"verified", known}};
    if (!known) answer["message"] = "no exception filter '" + name + "'; initialize lists them";
    result.push_back(answer);
  }
  if (session_) {
    session_->set_stop_on_nan(nan);
    session_->set_stop_on_checks(undefined);
  }
  return {{"breakpoints", result}};
}

Session& DebugAdapter::session() {
  if (!session_) throw RequestError("no shader is being debugged yet: send \"launch\" first");
  return *session_;
}

std::string DebugAdapter::take_console() {
  std::string text = console_.str();
  console_.str("");
  return text;
}

int DebugAdapter::thread_count() {
  return session().recording().stage == Stage::Fragment ? kQuadLanes : 1;
}

int DebugAdapter::thread_lane(int thread_id) {
  if (thread_id < 1 || thread_id > thread_count()) {
    throw RequestError("no thread " + std::to_string(thread_id) + "; the threads are 1 to " +
                       std::to_string(thread_count()));
  }
  const int lane = thread_id - 1;
  return lane == session().debugged_lane() ? -1 : lane;
}

json DebugAdapter::threads() {
  Session& debugged = session();
  const Recording& recording = debugged.recording();
  json list = json::array();
  if (recording.stage != Stage::Fragment) {
    list.push_back({{"id", 1}, {"name", recording.description}});
    return {{"threads", list}};
  }
  for (int lane = 0; lane < kQuadLanes; ++lane) {
    std::string name = "lane " + std::to_string(lane) + " pixel " + pixel_text(quad_lane_pixel(recording, lane));
    if (!quad_lane_covered(recording, lane)) name += " helper";
    if (lane == debugged.debugged_lane()) name += " (debugged)";
    list.push_back({{"id", lane + 1}, {"name", name}});
  }
  return {{"threads", list}};
}

json DebugAdapter::stack_trace(const json& arguments) {
  Session& debugged = session();
  const int lane = thread_lane(thread_id_of(arguments));
  json frames = json::array();
  if (lane < 0) {
    const std::vector<StackFrame> stack = debugged.frames();
    for (size_t k = 0; k < stack.size(); ++k) {
      frames.push_back({{"id", static_cast<int>(k) + 1},
                        {"name", stack[k].text},
                        {"source", source_json(stack[k].file)},
                        {"line", stack[k].line},
                        {"column", 1}});
    }
  } else if (debugged.running()) {
    // A neighbour lane is shown where its own trace stands: its statement, in its call.
    const TraceStep* step = quad_lane_step(debugged.recording(), lane, debugged.position());
    if (step != nullptr) {
      const Program& program = *debugged.recording().program;
      const std::string file = step->where.file < program.files.size() ? program.files[step->where.file] : "?";
      const uint32_t call = step->where.call;
      const std::string function =
          call != 0 && call < program.calls.size() ? program.calls[call].display_name : std::string("main");
      frames.push_back({{"id", 1000 * (lane + 1) + 1},
                        {"name", function + " (lane " + std::to_string(lane) + ")"},
                        {"source", source_json(file)},
                        {"line", step->where.line},
                        {"column", 1}});
    }
  }
  const size_t total = frames.size();
  const size_t start = std::min<size_t>(arguments.value("startFrame", 0), total);
  const size_t levels = arguments.value("levels", 0);
  json shown = json::array();
  for (size_t k = start; k < total && (levels == 0 || k < start + levels); ++k) shown.push_back(frames[k]);
  return {{"stackFrames", shown}, {"totalFrames", total}};
}

void DebugAdapter::configuration_done() {
  Session& debugged = session();
  if (debugged.recording().stop.stopped) {
    // A recording the budget cut opens where it stopped.
    report_stop(false);
    return;
  }
  if (stop_on_entry_) {
    debugged.start();
    report_stop(true);
  } else {
    debugged.run();
    report_stop(false);
  }
}

void DebugAdapter::move(const std::string& command, const json& arguments) {
  Session& debugged = session();
  nodes_.clear();
  if (!debugged.running()) {
    debugged.run();
  } else if (command == "next") {
    debugged.step(true);
  } else if (command == "stepIn") {
    debugged.step(false);
  } else if (command == "stepOut") {
    if (debugged.frames().size() > 1) {
      debugged.finish();
    } else {
      // GLSL's main has no caller: stepping out of it runs to the end, as leaving it does.
      debugged.continue_forward();
    }
  } else if (command == "continue") {
    debugged.continue_forward();
  } else if (command == "stepBack") {
    debugged.reverse_step(true);
  } else if (command == "reverseContinue") {
    debugged.reverse_continue();
  }
  report_stop(false);
}

void DebugAdapter::report_stop(bool entry) {
  Session& debugged = session();
  take_console();
  for (const std::string& logged : debugged.take_log_messages()) output("console", logged);
  const StopReport& stop = debugged.last_stop();
  json body = {{"threadId", debugged.debugged_lane() + 1}, {"allThreadsStopped", true}};
  switch (stop.reason) {
    case StopReport::Reason::Step:
      body["reason"] = entry ? "entry" : "step";
      break;
    case StopReport::Reason::Breakpoint:
      body["reason"] = "breakpoint";
      body["hitBreakpointIds"] = json::array({stop.breakpoint});
      break;
    case StopReport::Reason::Watchpoint:
      body["reason"] = "data breakpoint";
      body["text"] = stop.text;
      break;
    case StopReport::Reason::NanOrInf:
      body["reason"] = "exception";
      body["description"] = "NaN or Inf produced";
      body["text"] = stop.text;
      output("console", stop.text);
      break;
    case StopReport::Reason::Undefined:
      body["reason"] = "exception";
      body["description"] = std::string("Undefined: ") + undefined_label(stop.check);
      body["text"] = stop.text;
      output("console", stop.text);
      break;
    case StopReport::Reason::Finished:
      body["reason"] = "finished";
      body["description"] = std::string(stage_name(debugged.recording().stage)) + " shader finished";
      body["text"] = stop.text;
      output("console", std::string(stage_name(debugged.recording().stage)) + " shader finished: " + stop.text);
      break;
    case StopReport::Reason::BudgetStop:
      body["reason"] = "exception";
      body["description"] = "the step budget stopped the shader";
      body["text"] = stop.text;
      output("console", "The shader " + stop.text + ".");
      break;
  }
  event("stopped", body);
}

}  // namespace glint
