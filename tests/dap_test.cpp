// glint dap: the wire format, malformed messages, and each request on the
// lecture's Phong page, driven in-process through the adapter's sink (the
// node test in tests/dap/ drives the glint program with VS Code's client).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <arpa/inet.h>
#include <future>
#include <functional>
#include <netinet/in.h>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "tests/glint_process.h"
#include "tools/dap/adapter.h"
#include "tools/dap/protocol.h"
#include "tools/dap/transport.h"

namespace {

using nlohmann::json;
using glint::DebugAdapter;
using glint::FramedMessage;
using glint::MessageReader;

const std::string kSource = GLINT_SOURCE_DIR;
const std::string kPage = kSource + "/samples/w06_task2_phong.html";
const std::string kPhong = kPage + "#phong.vert,phong_phong.frag";

// A client in the test: sends requests, keeps every event, returns each response.
class Client {
 public:
  Client() : adapter_([this](const json& message) { messages_.push_back(message); }) {}

  json request(const std::string& command, const json& arguments = json::object()) {
    json message = {{"seq", ++sequence_}, {"type", "request"}, {"command", command}};
    if (!arguments.empty()) message["arguments"] = arguments;
    return raw(message.dump());
  }
  // Sends `text` as one message body; returns the response to it.
  json raw(const std::string& text) {
    const size_t before = messages_.size();
    adapter_.receive(text);
    for (size_t k = before; k < messages_.size(); ++k) {
      if (messages_[k]["type"] == "response") return messages_[k];
    }
    ADD_FAILURE() << "no response to " << text;
    return json::object();
  }
  // The events named `name` since message `from`.
  std::vector<json> events(const std::string& name, size_t from = 0) const {
    std::vector<json> found;
    for (size_t k = from; k < messages_.size(); ++k) {
      if (messages_[k]["type"] == "event" && messages_[k]["event"] == name) found.push_back(messages_[k]);
    }
    return found;
  }
  json last_stop() const {
    const std::vector<json> stops = events("stopped");
    return stops.empty() ? json::object() : stops.back()["body"];
  }
  size_t count() const { return messages_.size(); }
  DebugAdapter& adapter() { return adapter_; }

  // initialize, launch, the breakpoints of `file`, configurationDone.
  json start(const json& launch, const std::string& file = "", const json& breakpoints = json::array(),
             const json& filters = json::array()) {
    EXPECT_TRUE(request("initialize", {{"adapterID", "glint"}})["success"]);
    const json launched = request("launch", launch);
    if (!launched["success"]) return launched;
    EXPECT_EQ(events("initialized").size(), 1u);
    json placed;
    if (!file.empty()) placed = request("setBreakpoints", {{"source", {{"path", file}}}, {"breakpoints", breakpoints}});
    EXPECT_TRUE(request("setExceptionBreakpoints", {{"filters", filters}})["success"]);
    EXPECT_TRUE(request("configurationDone")["success"]);
    return placed;
  }
  int thread() const { return last_stop()["threadId"].get<int>(); }
  json frames() { return request("stackTrace", {{"threadId", thread()}})["body"]["stackFrames"]; }
  int line() {
    const json stack = frames();
    return stack.empty() ? 0 : stack[0]["line"].get<int>();
  }
  // The variables of scope `name` in the innermost frame.
  json scope(const std::string& name) {
    const json stack = frames();
    const json scopes = request("scopes", {{"frameId", stack[0]["id"]}})["body"]["scopes"];
    for (const json& scope : scopes) {
      if (scope["name"] == name) {
        return request("variables", {{"variablesReference", scope["variablesReference"]}})["body"]["variables"];
      }
    }
    ADD_FAILURE() << "no scope " << name << " in " << scopes.dump();
    return json::array();
  }
  json variable(const std::string& scope_name, const std::string& name) {
    for (const json& variable : scope(scope_name)) {
      if (variable["name"] == name) return variable;
    }
    ADD_FAILURE() << "no variable " << name << " in " << scope_name;
    return json::object();
  }
  json move(const std::string& command) {
    const json response = request(command, {{"threadId", thread()}});
    EXPECT_TRUE(response["success"]) << response.dump();
    return last_stop();
  }

 private:
  std::vector<json> messages_;
  int sequence_ = 0;
  DebugAdapter adapter_;
};

json phong_at(int x, int y) { return {{"program", kPhong}, {"pixel", {x, y}}}; }

TEST(DapFraming, CutsMessagesThatArriveInPieces) {
  const std::string first = R"({"seq":1})", second = R"({"seq":2,"text":"é"})";
  const std::string wire = glint::frame_message(first) + glint::frame_message(second);
  MessageReader reader;
  std::vector<std::string> bodies;
  for (char byte : wire) {
    reader.add(&byte, 1);
    while (std::optional<FramedMessage> message = reader.next()) {
      ASSERT_TRUE(message->ok()) << message->error;
      bodies.push_back(message->body);
    }
  }
  EXPECT_EQ(bodies, (std::vector<std::string>{first, second}));
  EXPECT_EQ(reader.pending(), 0u);
}

TEST(DapFraming, SkipsABadHeaderAndReadsTheNextMessage) {
  MessageReader reader;
  const std::string wire = "Content-Type: json\r\n\r\n" + std::string("Content-Length: 12x\r\n\r\n") +
                           glint::frame_message("{}");
  reader.add(wire.data(), wire.size());
  std::optional<FramedMessage> missing = reader.next();
  ASSERT_TRUE(missing);
  EXPECT_NE(missing->error.find("without Content-Length"), std::string::npos) << missing->error;
  std::optional<FramedMessage> not_number = reader.next();
  ASSERT_TRUE(not_number);
  EXPECT_NE(not_number->error.find("not a whole number"), std::string::npos) << not_number->error;
  std::optional<FramedMessage> good = reader.next();
  ASSERT_TRUE(good && good->ok());
  EXPECT_EQ(good->body, "{}");
}

TEST(DapFraming, RefusesAContentLengthTooLargeToAwait) {
  MessageReader reader;
  const std::string wire = "Content-Length: 99999999999\r\n\r\n";
  reader.add(wire.data(), wire.size());
  std::optional<FramedMessage> message = reader.next();
  ASSERT_TRUE(message);
  EXPECT_NE(message->error.find("more than"), std::string::npos) << message->error;
}

TEST(DapMalformed, EachBadMessageGetsAnErrorResponse) {
  Client client;
  const json not_json = client.raw("{\"seq\": 1, \"type\": ");
  EXPECT_FALSE(not_json["success"]);
  EXPECT_NE(not_json["message"].get<std::string>().find("not JSON"), std::string::npos) << not_json.dump();
  const json not_request = client.raw("[1, 2]");
  EXPECT_FALSE(not_request["success"]);
  EXPECT_NE(not_request["message"].get<std::string>().find("not a request"), std::string::npos);
  const json no_command = client.raw(R"({"seq": 7, "type": "request"})");
  EXPECT_FALSE(no_command["success"]);
  EXPECT_EQ(no_command["request_seq"], 7);
  const json unknown = client.request("frobnicate");
  EXPECT_FALSE(unknown["success"]);
  EXPECT_EQ(unknown["message"], "unknown request 'frobnicate'");
  const json early = client.request("stackTrace", {{"threadId", 1}});
  EXPECT_FALSE(early["success"]);
  EXPECT_NE(early["message"].get<std::string>().find("launch"), std::string::npos);
  const json bad_arguments = client.raw(R"({"seq": 9, "type": "request", "command": "launch", "arguments": 5})");
  EXPECT_FALSE(bad_arguments["success"]);
  EXPECT_FALSE(client.adapter().ended());
}

TEST(DapMalformed, MissingOrWrongArgumentsAreRefused) {
  Client client;
  EXPECT_FALSE(client.request("launch", {{"program", kPhong}})["success"]) << "neither pixel nor vertexIndex";
  const json wrong_pixel = client.request("launch", {{"program", kPhong}, {"pixel", "somewhere"}});
  EXPECT_FALSE(wrong_pixel["success"]);
  const json outside = client.request("launch", {{"program", kPhong}, {"pixel", {900, 10}}});
  EXPECT_FALSE(outside["success"]);
  client.start(phong_at(200, 200));
  EXPECT_FALSE(client.request("setBreakpoints", json::object())["success"]) << "no source";
  EXPECT_FALSE(client.request("variables", json::object())["success"]);
  EXPECT_FALSE(client.request("variables", {{"variablesReference", 999}})["success"]);
  EXPECT_FALSE(client.request("scopes", {{"frameId", "top"}})["success"]);
  EXPECT_FALSE(client.request("stackTrace", {{"threadId", 9}})["success"]);
  EXPECT_FALSE(client.request("evaluate", {{"expression", "L +"}})["success"]);
  EXPECT_FALSE(client.request("launch", phong_at(200, 200))["success"]) << "launched twice";
  // The session goes on after every refusal.
  EXPECT_TRUE(client.request("threads")["success"]);
}

TEST(DapSession, BreakpointsBindInThePageAndAConditionDecides) {
  Client client;
  // Line 66 is blank: the breakpoint binds at line 67, the next with code.
  const json placed = client.start(phong_at(200, 200), kPage,
                                   json::array({{{"line", 83}}, {{"line", 66}, {"condition", "ka > 0.5"}},
                                                {{"line", 64}, {"condition", "ka > 0.2"}}}));
  ASSERT_EQ(placed["body"]["breakpoints"].size(), 3u);
  EXPECT_EQ(placed["body"]["breakpoints"][1]["line"], 67);
  for (const json& breakpoint : placed["body"]["breakpoints"]) EXPECT_TRUE(breakpoint["verified"]);
  EXPECT_EQ(client.last_stop()["reason"], "breakpoint");
  EXPECT_EQ(client.line(), 83);
  EXPECT_EQ(client.frames()[0]["source"]["path"], kPage);
  // ka is 0.3: the condition at 67 never holds, the one at 64 does.
  client.move("continue");
  EXPECT_EQ(client.line(), 64);
  EXPECT_EQ(client.frames().size(), 2u) << "PhongReflection called from main";
  EXPECT_EQ(client.frames()[1]["line"], 85);
  const json end = client.move("continue");
  EXPECT_EQ(end["reason"], "finished");
  EXPECT_NE(end["text"].get<std::string>().find("gl_FragColor"), std::string::npos);
}

TEST(DapSession, StepsForwardsAndBack) {
  Client client;
  client.start({{"program", kPhong}, {"pixel", {200, 200}}, {"stopOnEntry", true}});
  EXPECT_EQ(client.last_stop()["reason"], "entry");
  EXPECT_EQ(client.line(), 80);
  client.move("next");
  EXPECT_EQ(client.line(), 81);
  client.move("next");
  client.move("next");
  client.move("next");
  EXPECT_EQ(client.line(), 85);
  client.move("stepIn");
  EXPECT_EQ(client.line(), 62);
  client.move("stepOut");
  EXPECT_EQ(client.line(), 86);
  client.move("stepBack");
  EXPECT_EQ(client.line(), 85);
  client.move("reverseContinue");
  EXPECT_EQ(client.line(), 80);
}

// The values a scope shows are the bits `glint trace --json` has at the same pixel.
TEST(DapSession, ScopeValuesAreTheTracedOnes) {
  using glint::testing_support::glint_command;
  using glint::testing_support::run_command;
  const glint::testing_support::Outcome traced =
      run_command(glint_command("trace '" + kPhong + "' --pixel 200,200 --json 2>/dev/null"));
  ASSERT_EQ(traced.exit_code, 0);
  const json trace = json::parse(traced.output);
  json written;  // the last value each variable was given before line 85
  for (const json& step : trace["steps"]) {
    if (step["line"] == 85) break;
    for (const json& value : step["values"]) written[value["name"].get<std::string>()] = value["value"];
  }
  ASSERT_TRUE(written.contains("V"));

  Client client;
  client.start(phong_at(200, 200), kPage, json::array({{{"line", 85}}}));
  ASSERT_EQ(client.line(), 85);
  int compared = 0;
  for (const json& variable : client.scope("Locals")) {
    const std::string name = variable["name"];
    if (!written.contains(name)) {
      EXPECT_EQ(variable["value"], "<not yet assigned>") << name;
      continue;
    }
    const json parts = client.request("variables", {{"variablesReference", variable["variablesReference"]}});
    const json& components = parts["body"]["variables"];
    ASSERT_EQ(components.size(), written[name].size()) << name;
    for (size_t k = 0; k < components.size(); ++k) {
      const float shown = std::stof(components[k]["value"].get<std::string>());
      EXPECT_EQ(shown, written[name][k].get<float>()) << name << "[" << k << "]";
      ++compared;
    }
  }
  EXPECT_EQ(compared, 12) << "C, L, N and V";
  // A value the shader has not written yet says so.
  client.move("stepIn");
  EXPECT_EQ(client.variable("Locals", "ka")["value"], "<not yet assigned>");
  EXPECT_EQ(client.variable("Arguments", "V")["type"], "vec3");
  EXPECT_EQ(client.variable("Varyings", "normal_vector")["type"], "vec3");
  EXPECT_EQ(client.variable("Uniforms", "light_position")["value"], "(5, 5, 5)");
  EXPECT_EQ(client.variable("Built-ins", "gl_FrontFacing")["value"], "true");
  EXPECT_EQ(client.variable("Built-ins", "gl_FragColor")["value"], "<not yet assigned>");
}

TEST(DapSession, EvaluatesExpressionsInScope) {
  Client client;
  client.start(phong_at(200, 200), kPage, json::array({{{"line", 85}}}));
  const json sum = client.request("evaluate", {{"expression", "dot(N, L)"}, {"context", "watch"}});
  ASSERT_TRUE(sum["success"]) << sum.dump();
  const json n = client.request("evaluate", {{"expression", "N"}})["body"];
  const json l = client.request("evaluate", {{"expression", "L"}})["body"];
  const auto component = [&](const json& vector, int k) {
    const json parts = client.request("variables", {{"variablesReference", vector["variablesReference"]}});
    return std::stof(parts["body"]["variables"][k]["value"].get<std::string>());
  };
  float dot = 0.0f;
  for (int k = 0; k < 3; ++k) dot += component(n, k) * component(l, k);
  EXPECT_NEAR(std::stof(sum["body"]["result"].get<std::string>()), dot, 1e-6);
  EXPECT_EQ(sum["body"]["type"], "float");
  const json later = client.request("evaluate", {{"expression", "shaded_color"}, {"context", "hover"}});
  EXPECT_FALSE(later["success"]);
  EXPECT_NE(later["message"].get<std::string>().find("not been assigned yet"), std::string::npos);
  const json command = client.request("evaluate", {{"expression", "-exec info program"}, {"context", "repl"}});
  EXPECT_NE(command["body"]["result"].get<std::string>().find("Recorded the fragment"), std::string::npos);
}

TEST(DapSession, SetVariableReplaysFromThere) {
  Client client;
  client.start(phong_at(200, 200), kPage, json::array({{{"line", 63}}}));
  const json before_end = [&] {
    Client other;
    other.start(phong_at(200, 200));
    return other.last_stop();
  }();
  std::map<std::string, int> references;
  const json scopes = client.request("scopes", {{"frameId", client.frames()[0]["id"]}})["body"]["scopes"];
  for (const json& scope : scopes) references[scope["name"]] = scope["variablesReference"];
  // A uniform is the draw's, not the invocation's: refused, with the reason.
  const json uniform = client.request(
      "setVariable", {{"variablesReference", references["Uniforms"]}, {"name", "light_position"}, {"value", "vec3(0.0)"}});
  EXPECT_FALSE(uniform["success"]);
  EXPECT_NE(uniform["message"].get<std::string>().find("uniform"), std::string::npos) << uniform.dump();
  const json set =
      client.request("setVariable", {{"variablesReference", references["Locals"]}, {"name", "ka"}, {"value", "0.9"}});
  ASSERT_TRUE(set["success"]) << set.dump();
  EXPECT_EQ(set["body"]["value"], "0.9");
  const json end = client.move("continue");
  EXPECT_EQ(end["reason"], "finished");
  EXPECT_NE(end["text"], before_end["text"]) << "the ambient term changed the colour";
}

TEST(DapSession, LogPointsLogAndHitCountsGate) {
  Client client;
  const size_t from = client.count();
  client.start(phong_at(200, 200), kPage,
               json::array({{{"line", 64}, {"logMessage", "ka is {ka}, kd is {kd}"}}, {{"line", 83}, {"hitCondition", "2"}}}));
  // Line 83 runs once, so a breakpoint that waits for its second hit never stops.
  EXPECT_EQ(client.last_stop()["reason"], "finished");
  bool logged = false;
  for (const json& output : client.events("output", from)) {
    logged = logged || output["body"]["output"] == "ka is 0.3, kd is 0.5\n";
  }
  EXPECT_TRUE(logged);
}

TEST(DapSession, HitConditionThatIsNoCountIsRefused) {
  Client client;
  const json placed = client.start(phong_at(200, 200), kPage, json::array({{{"line", 85}, {"hitCondition", "% x"}}}));
  EXPECT_FALSE(placed["body"]["breakpoints"][0]["verified"]);
  EXPECT_NE(placed["body"]["breakpoints"][0]["message"].get<std::string>().find("hit count"), std::string::npos);
}

TEST(DapSession, TheQuadsFourLanesAreThreads) {
  Client client;
  client.start(phong_at(200, 200), kPage, json::array({{{"line", 83}}}));
  const json threads = client.request("threads")["body"]["threads"];
  ASSERT_EQ(threads.size(), 4u);
  int debugged = 0;
  for (const json& thread : threads) {
    const std::string name = thread["name"];
    if (name.find("(debugged)") != std::string::npos) {
      ++debugged;
      EXPECT_EQ(thread["id"], client.thread());
      EXPECT_NE(name.find("(200, 200)"), std::string::npos) << name;
    }
  }
  EXPECT_EQ(debugged, 1);
  // A neighbour's frame and its own value of N, which differs from the debugged lane's.
  const int neighbour = client.thread() == 4 ? 3 : 4;
  const json frames = client.request("stackTrace", {{"threadId", neighbour}})["body"]["stackFrames"];
  ASSERT_EQ(frames.size(), 1u);
  const json theirs = client.request("evaluate", {{"expression", "N"}, {"frameId", frames[0]["id"]}});
  const json ours = client.request("evaluate", {{"expression", "N"}});
  ASSERT_TRUE(theirs["success"]) << theirs.dump();
  EXPECT_NE(theirs["body"]["result"], ours["body"]["result"]);
}

TEST(DapSession, LoadedSourcesAreThePagesScriptBlocks) {
  Client client;
  client.start(phong_at(200, 200));
  const json sources = client.request("loadedSources")["body"]["sources"];
  ASSERT_EQ(sources.size(), 2u);
  for (const json& source : sources) {
    EXPECT_EQ(source["path"], kPage);
    const json text = client.request("source", {{"sourceReference", source["sourceReference"]}});
    ASSERT_TRUE(text["success"]);
    EXPECT_NE(text["body"]["content"].get<std::string>().find("void main()"), std::string::npos);
  }
  EXPECT_EQ(sources[1]["name"], "phong_phong.frag");
  EXPECT_FALSE(client.request("source", {{"sourceReference", 7}})["success"]);
  EXPECT_FALSE(client.request("source", {{"source", {{"path", "/etc/passwd"}}}})["success"]);
}

TEST(DapSession, TheNanExceptionStopsWhereNanIsWritten) {
  const std::string page = kSource + "/tests/data/render/nan_specular.html";
  Client client;
  client.start({{"program", page}, {"pixel", {40, 12}}, {"size", "120x120"}}, "", json::array(),
               json::array({"nan"}));
  const json stop = client.last_stop();
  EXPECT_EQ(stop["reason"], "exception");
  EXPECT_EQ(stop["description"], "NaN or Inf produced");
  EXPECT_NE(stop["text"].get<std::string>().find("NaN written at " + page + ":38"), std::string::npos) << stop.dump();
  // Without the filter the same run finishes.
  Client plain;
  plain.start({{"program", page}, {"pixel", {40, 12}}, {"size", "120x120"}});
  EXPECT_EQ(plain.last_stop()["reason"], "finished");
}

TEST(DapSession, AnUndefinedBehaviourFilterStopsWhereItHappens) {
  const std::string page = kSource + "/tests/data/render/nan_specular.html";
  Client client;
  client.request("initialize");
  const json capabilities = client.request("initialize")["body"];
  std::vector<std::string> filters;
  for (const json& filter : capabilities["exceptionBreakpointFilters"]) filters.push_back(filter["filter"]);
  EXPECT_NE(std::find(filters.begin(), filters.end(), "pow-domain"), filters.end());
  EXPECT_NE(std::find(filters.begin(), filters.end(), "divide-by-zero"), filters.end());
  client.start({{"program", page}, {"pixel", {40, 12}}, {"size", "120x120"}}, "", json::array(),
               json::array({"pow-domain"}));
  const json stop = client.last_stop();
  EXPECT_EQ(stop["reason"], "exception");
  EXPECT_NE(stop["description"].get<std::string>().find("pow(x, y)"), std::string::npos) << stop.dump();
  EXPECT_NE(stop["text"].get<std::string>().find("(pow-domain) at " + page + ":38"), std::string::npos)
      << stop.dump();
  EXPECT_EQ(client.line(), 39) << "stopped after the statement that did it";
  // A kind the shader never does lets it run to its end.
  Client other;
  other.start({{"program", page}, {"pixel", {40, 12}}, {"size", "120x120"}}, "", json::array(),
              json::array({"divide-by-zero", "sqrt-domain"}));
  EXPECT_EQ(other.last_stop()["reason"], "finished");
  const json unknown = other.request("setExceptionBreakpoints", {{"filters", {"everything"}}});
  EXPECT_FALSE(unknown["body"]["breakpoints"][0]["verified"]);
}

TEST(DapSession, AShaderThatNeverEndsStopsAtTheBudget) {
  Client client;
  client.start({{"program", kSource + "/tests/data/debug/endless_loop.html"},
                {"pixel", {40, 30}},
                {"size", {64, 64}},
                {"stepBudget", 2000}});
  const json stop = client.last_stop();
  EXPECT_EQ(stop["reason"], "exception");
  EXPECT_NE(stop["text"].get<std::string>().find("step budget of 2000 instructions reached"), std::string::npos)
      << stop.dump();
  client.move("stepBack");
  EXPECT_GT(client.line(), 0);
}

TEST(DapSession, CompileErrorsAreOutputWithTheirLine) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / ("glint_dap_" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  const std::string fragment = (folder / "broken.frag").string();
  std::ofstream(fragment) << "precision mediump float;\n\nvoid main() {\n  gl_FragColor = vec4(1.0, 0.0, 0.0) * undefined_name;\n}\n";
  Client client;
  client.request("initialize");
  const json launched = client.request(
      "launch", {{"program", fragment}, {"vertex", kSource + "/tests/data/check/base.vert"}, {"pixel", {250, 250}}});
  EXPECT_FALSE(launched["success"]);
  bool with_line = false;
  for (const json& output : client.events("output")) {
    const json& body = output["body"];
    with_line = with_line || (body["category"] == "stderr" && body.value("line", 0) == 4 &&
                              body["source"]["path"] == fragment &&
                              body["output"].get<std::string>().find("undefined_name") != std::string::npos);
  }
  EXPECT_TRUE(with_line);
  EXPECT_EQ(client.events("terminated").size(), 1u);
  std::filesystem::remove_all(folder);
}

TEST(DapTransport, ServesUntilDisconnectAndEndsAtEndOfInput) {
  int requests[2], responses[2];
  ASSERT_EQ(pipe(requests), 0);
  ASSERT_EQ(pipe(responses), 0);
  const std::string wire = glint::frame_message(R"({"seq":1,"type":"request","command":"initialize"})") +
                           "Content-Length: nine\r\n\r\n" +
                           glint::frame_message(R"({"seq":2,"type":"request","command":"disconnect"})");
  ASSERT_EQ(write(requests[1], wire.data(), wire.size()), static_cast<ssize_t>(wire.size()));
  close(requests[1]);
  EXPECT_EQ(glint::serve_debug_adapter(requests[0], responses[1]), 0);
  close(responses[1]);
  std::string answered;
  char buffer[4096];
  ssize_t count;
  while ((count = read(responses[0], buffer, sizeof buffer)) > 0) answered.append(buffer, static_cast<size_t>(count));
  MessageReader reader;
  reader.add(answered.data(), answered.size());
  std::vector<json> messages;
  while (std::optional<FramedMessage> message = reader.next()) messages.push_back(json::parse(message->body));
  ASSERT_EQ(messages.size(), 3u);
  EXPECT_TRUE(messages[0]["success"]);
  EXPECT_FALSE(messages[1]["success"]);
  EXPECT_EQ(messages[2]["command"], "disconnect");
  close(requests[0]);
  close(responses[0]);

  // The glint program: end of input ends it cleanly.
  const glint::testing_support::Outcome ended =
      glint::testing_support::run_command(glint::testing_support::glint_command("dap < /dev/null"));
  EXPECT_EQ(ended.exit_code, 0);
}

// What a client on the port gets back for `wire`, and the server's exit code.
struct PortSession {
  std::string answered;
  int code = -1;
  std::string token;
};

PortSession over_the_port(const std::function<std::string(const std::string& token)>& wire_for) {
  std::promise<std::pair<int, std::string>> listening;
  std::future<std::pair<int, std::string>> port = listening.get_future();
  PortSession session;
  std::thread server([&] {
    session.code = glint::serve_debug_adapter_on_port(
        0, [&](int chosen, const std::string& token) { listening.set_value({chosen, token}); });
  });
  const auto [chosen, token] = port.get();
  session.token = token;
  EXPECT_GT(chosen, 0);
  const int connection = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(chosen));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(connect(connection, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  const std::string wire = wire_for(token);
  EXPECT_EQ(write(connection, wire.data(), wire.size()), static_cast<ssize_t>(wire.size()));
  char buffer[4096];
  ssize_t count;
  while ((count = read(connection, buffer, sizeof buffer)) > 0) session.answered.append(buffer, static_cast<size_t>(count));
  close(connection);
  server.join();
  return session;
}

TEST(DapTransport, ListensOnLoopbackForOneConnection) {
  const PortSession session = over_the_port([](const std::string&) {
    return glint::frame_message(R"({"seq":1,"type":"request","command":"initialize"})") +
           glint::frame_message(R"({"seq":2,"type":"request","command":"disconnect"})");
  });
  EXPECT_EQ(session.code, 0);
  EXPECT_NE(session.answered.find("\"supportsStepBack\":true"), std::string::npos);
  EXPECT_NE(session.answered.find("\"command\":\"disconnect\""), std::string::npos);
}

// Anyone on this machine can reach a port: a launch without the printed
// token, or with another, opens nothing; with it the session starts.
TEST(DapTransport, APortServesOnlyALaunchThatGivesItsToken) {
  const std::string page = std::string(GLINT_SOURCE_DIR) + "/samples/w06_task2_phong.html#phong.vert,phong_phong.frag";
  const auto launch = [&](int seq, const std::string& token) {
    nlohmann::json arguments = {{"program", page}, {"pixel", {200, 200}}};
    if (!token.empty()) arguments["token"] = token;
    return glint::frame_message(
        nlohmann::json{{"seq", seq}, {"type", "request"}, {"command", "launch"}, {"arguments", arguments}}.dump());
  };
  const PortSession session = over_the_port([&](const std::string& token) {
    return glint::frame_message(R"({"seq":1,"type":"request","command":"initialize"})") + launch(2, "") +
           launch(3, std::string(token.size(), '0')) +
           glint::frame_message(R"({"seq":4,"type":"request","command":"threads"})") + launch(5, token) +
           glint::frame_message(R"({"seq":6,"type":"request","command":"threads"})") +
           glint::frame_message(R"({"seq":7,"type":"request","command":"disconnect"})");
  });
  EXPECT_EQ(session.code, 0);
  EXPECT_EQ(session.token.size(), 32u);
  std::map<int, bool> success;
  for (size_t at = session.answered.find("\r\n\r\n"); at != std::string::npos;
       at = session.answered.find("\r\n\r\n", at + 4)) {
    const size_t next = session.answered.find("Content-Length", at);
    const nlohmann::json message = nlohmann::json::parse(
        session.answered.substr(at + 4, next == std::string::npos ? std::string::npos : next - at - 4), nullptr, false);
    if (message.is_object() && message.value("type", "") == "response")
      success[message["request_seq"].get<int>()] = message["success"].get<bool>();
  }
  EXPECT_TRUE(success[1]) << "initialize is served before the token";
  EXPECT_FALSE(success[2]) << "a launch without the token";
  EXPECT_FALSE(success[3]) << "a launch with another token";
  EXPECT_FALSE(success[4]) << "nothing else before it";
  EXPECT_TRUE(success[5]) << session.answered.substr(0, 2000);
  EXPECT_TRUE(success[6]);
  EXPECT_NE(session.answered.find("give the launch request the token"), std::string::npos);
}

}  // namespace
