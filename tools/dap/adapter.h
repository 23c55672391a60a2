// The Debug Adapter Protocol over one debugging Session: requests in,
// responses and events out through a sink, so that a transport (stdin and
// stdout, a loopback socket) or a test drives it alike. Every request is
// answered; one that cannot be carried out gets success false and a
// message that says why, never a crash.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/debug/session.h"
#include "tools/scene/scene_input.h"

namespace glint {

// A request that cannot be carried out; its message is the response's.
class RequestError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DebugAdapter {
 public:
  using Sink = std::function<void(const nlohmann::json& message)>;
  // With a `required_token` (a port anyone on this machine may reach), only
  // initialize and disconnect are served until a launch gives that token.
  explicit DebugAdapter(Sink sink, std::string required_token = "");
  ~DebugAdapter();

  // One message's JSON text, as the wire carried it.
  void receive(const std::string& text);
  // A message the wire could not carry (a bad header): answered with an error response.
  void refuse(const std::string& why);
  // Whether the client disconnected (or terminated the session).
  bool ended() const { return ended_; }

 private:
  // What a variablesReference stands for: a scope, or a value whose parts are listed.
  struct VariableNode {
    enum class Kind : uint8_t { Locals, Arguments, Varyings, Uniforms, BuiltIns, Parts };
    Kind kind = Kind::Parts;
    int lane = -1;           // the quad lane (thread) it is read in; -1 for the debugged lane
    std::string expression;  // Parts: the value's GLSL expression
    Type type;
  };
  using json = nlohmann::json;

  void answer(const json& request);
  void respond(const json& request, bool success, const json& body, const std::string& message = "");
  void event(const std::string& name, const json& body);
  void output(const std::string& category, const std::string& text, const json& extra = json::object());

  // The requests (adapter.cpp, adapter_launch.cpp, adapter_values.cpp).
  json initialize(const json& arguments);
  json launch(const json& arguments);
  json set_breakpoints(const json& arguments);
  json set_exception_breakpoints(const json& arguments);
  void configuration_done();
  json threads();
  json stack_trace(const json& arguments);
  json scopes(const json& arguments);
  json variables(const json& arguments);
  json evaluate(const json& arguments);
  json set_variable(const json& arguments);
  json loaded_sources();
  json source(const json& arguments);
  // Carries out a movement ("next", "continue", …) and reports the stop.
  void move(const std::string& command, const json& arguments);

  Session& session();
  // Text the session printed since the last call.
  std::string take_console();
  // The stopped event of where the session stands; `entry` for stopOnEntry.
  void report_stop(bool entry);
  json source_json(const std::string& file);
  // The file of the session a client's path names, or "" when none.
  std::string session_file(const std::string& path);
  int thread_lane(int thread_id);
  int thread_count();
  // A value's entry for a variables or evaluate response.
  json value_json(const std::string& name, const std::string& expression, const std::string& text, const Type& type,
                  int lane);
  int add_node(VariableNode node);
  std::vector<ShownVariable> built_ins(Digits digits);

  Sink sink_;
  std::string required_token_;
  bool admitted_ = false;
  int sequence_ = 1;
  bool ended_ = false;
  bool stop_on_entry_ = false;
  SceneOptions scene_;
  std::unique_ptr<LoadedScene> loaded_;
  std::ostringstream console_;
  std::unique_ptr<Session> session_;
  std::map<std::string, std::vector<int>> breakpoints_;  // each file's breakpoints, by the session's numbers
  std::vector<VariableNode> nodes_;  // variablesReference k is nodes_[k - 1]; cleared at each move
};

}  // namespace glint
