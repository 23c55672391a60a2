// glint debug: scripted sessions piped on standard input, compared with
// their expected transcripts, and one session under a real pseudo-terminal
// proving the readline prompt and line editing.
//
// Each tests/data/debug/NAME.gdb starts with a line "# glint debug ARGUMENTS";
// the session's output (stdout and stderr) must equal NAME.expected exactly.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <poll.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include "frontend/frontend.h"
#include "interp/executor.h"
#include "tests/glint_process.h"

namespace {

using glint::testing_support::glint_command;
using glint::testing_support::run_command;

const std::filesystem::path kDataDir = std::filesystem::path(GLINT_SOURCE_DIR) / "tests" / "data" / "debug";

std::string read_text(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// A readable account of how two transcripts differ, from diff(1).
std::string difference(const std::string& expected, const std::string& actual, const std::string& name) {
  const std::filesystem::path directory = std::filesystem::temp_directory_path();
  const std::filesystem::path expected_path = directory / ("glint_debug_" + name + ".expected");
  const std::filesystem::path actual_path = directory / ("glint_debug_" + name + ".actual");
  std::ofstream(expected_path, std::ios::binary) << expected;
  std::ofstream(actual_path, std::ios::binary) << actual;
  return run_command("diff -u " + expected_path.string() + " " + actual_path.string()).output;
}

// Runs NAME.gdb and compares with NAME.expected.
void check_transcript(const std::string& name) {
  const std::filesystem::path script = kDataDir / (name + ".gdb");
  const std::string commands = read_text(script);
  const std::string header = "# glint debug ";
  ASSERT_EQ(commands.rfind(header, 0), 0u) << script << " must start with '" << header << "ARGUMENTS'";
  const std::string arguments = commands.substr(header.size(), commands.find('\n') - header.size());
  const auto outcome = run_command("cd " + kDataDir.string() + " && " + glint_command("debug " + arguments) + " < " +
                                   script.string() + " 2>&1");
  EXPECT_EQ(outcome.exit_code, 0) << outcome.output;
  const std::filesystem::path expected_path = kDataDir / (name + ".expected");
  if (std::getenv("GLINT_UPDATE_TRANSCRIPTS") != nullptr) std::ofstream(expected_path, std::ios::binary) << outcome.output;
  const std::string expected = read_text(expected_path);
  EXPECT_EQ(expected, outcome.output) << "transcript " << name << " differs:\n"
                                      << difference(expected, outcome.output, name);
}

glint::Type float_type(uint8_t components) {
  glint::Type type;
  type.base = glint::Type::Base::Float;
  type.vector_size = components;
  return type;
}

// The expression compiler on its own: its Program reads the scope as uniforms.
TEST(DebugExpression, CompilesAndRunsOverTheScope) {
  const glint::CompiledExpression compiled =
      glint::compile_expression("normalize(v) * scale", glint::Stage::Fragment, {{"v", float_type(3)}, {"scale", float_type(1)}});
  ASSERT_TRUE(compiled.ok()) << compiled.error;
  EXPECT_EQ(compiled.type.glsl_name(), "vec3");
  ASSERT_EQ(compiled.result_registers.size(), 3u);
  glint::Executor executor(compiled.program);
  const float v[3] = {3.0f, 0.0f, 4.0f};
  for (const glint::Variable& uniform : compiled.program.uniforms) {
    if (uniform.first_register == glint::kNoRegister) continue;
    for (uint32_t k = 0; k < uniform.type.register_count(); ++k) {
      executor.broadcast(uniform.first_register + k, glint::Scalar{uniform.name == "v" ? v[k] : 2.0f});
    }
  }
  ASSERT_FALSE(executor.run(1, glint::ExecutionOptions{}).failed());
  EXPECT_FLOAT_EQ(executor.lanes(compiled.result_registers[0])[0].f, 1.2f);
  EXPECT_FLOAT_EQ(executor.lanes(compiled.result_registers[1])[0].f, 0.0f);
  EXPECT_FLOAT_EQ(executor.lanes(compiled.result_registers[2])[0].f, 1.6f);
}

TEST(DebugExpression, ReportsGlslangsMessage) {
  const glint::CompiledExpression compiled =
      glint::compile_expression("v + nosuch", glint::Stage::Fragment, {{"v", float_type(3)}});
  EXPECT_FALSE(compiled.ok());
  EXPECT_NE(compiled.error.find("'nosuch' : undeclared identifier"), std::string::npos) << compiled.error;
  EXPECT_EQ(compiled.error.find("ERROR"), std::string::npos) << compiled.error;
}

TEST(DebugTranscript, BreakpointsSteppingAndFinish) { check_transcript("stepping"); }
TEST(DebugTranscript, ReverseExecution) { check_transcript("reverse"); }
TEST(DebugTranscript, PrintingExpressions) { check_transcript("expressions"); }
TEST(DebugTranscript, InfoListAndBacktrace) { check_transcript("inspect"); }
TEST(DebugTranscript, QuadVertexAndPixel) { check_transcript("quad_vertex_pixel"); }
TEST(DebugTranscript, ContinueToNan) { check_transcript("nan"); }
TEST(DebugTranscript, HelpAndMistakes) { check_transcript("mistakes"); }
TEST(DebugTranscript, VertexSession) { check_transcript("vertex"); }
// A point's fragment names its point and its one vertex.
TEST(DebugTranscript, PointSprite) { check_transcript("point_sprite"); }
// A varying a point's fragment shader does not read is its one vertex's value.
TEST(DebugTranscript, PointUnreadVarying) { check_transcript("point_unread_varying"); }

// A shader stopped by the step budget opens at the stop, in the loop, with its iterations to walk back through.
TEST(DebugTranscript, StoppedAtTheStepBudget) { check_transcript("budget"); }
TEST(DebugTranscript, StoppedAtTheRecordingLimit) { check_transcript("budget_limit"); }
TEST(DebugTranscript, VertexStoppedAtTheStepBudget) { check_transcript("budget_vertex"); }
// An array, struct or output the invocation has written only in part shows the rest as not assigned.
TEST(DebugTranscript, PartlyAssignedValues) { check_transcript("partly_assigned"); }
TEST(DebugTranscript, Watchpoints) { check_transcript("watch"); }
TEST(DebugTranscript, TemporaryBreakpointsUntilAndAdvance) { check_transcript("tbreak_until"); }
TEST(DebugTranscript, ValueHistory) { check_transcript("history"); }
TEST(DebugTranscript, SetVariableReplays) { check_transcript("set_var"); }
TEST(DebugTranscript, CallingTheShadersFunctions) { check_transcript("functions"); }

TEST(DebugCommandLine, NeedsAPixelOrAVertex) {
  const auto outcome = run_command("cd " + kDataDir.string() + " && " +
                                   glint_command("debug phong_wrong_view.html < /dev/null 2>&1"));
  EXPECT_EQ(outcome.exit_code, 2);
  EXPECT_NE(outcome.output.find("--pixel X,Y or --vertex N"), std::string::npos) << outcome.output;
}

TEST(DebugCommandLine, BackgroundPixelIsAClearError) {
  const auto outcome = run_command("cd " + kDataDir.string() + " && " +
                                   glint_command("debug phong_wrong_view.html --size 64x64 --pixel 0,0 < /dev/null 2>&1"));
  EXPECT_EQ(outcome.exit_code, 2);
  EXPECT_NE(outcome.output.find("background"), std::string::npos) << outcome.output;
}

// A fragment session needs the vertex stage to finish; when it cannot, the
// message names the loop and the command that opens a vertex instead.
TEST(DebugCommandLine, StoppedVertexStageNamesTheVertexCommand) {
  const auto outcome = run_command("cd " + kDataDir.string() + " && " +
                                   glint_command("debug endless_vertex.html --size 64x64 --pixel 40,30 "
                                                 "--step-budget 600 < /dev/null 2>&1"));
  EXPECT_EQ(outcome.exit_code, 1) << outcome.output;
  EXPECT_NE(outcome.output.find("step budget of 600 instructions exceeded; the loop at line 15 may never end"),
            std::string::npos)
      << outcome.output;
  EXPECT_NE(outcome.output.find("glint debug endless_vertex.html --size 64x64 --frame 0 --step-budget 600 "
                                "--vertex-index 0 --mesh 0 opens one of its vertices"),
            std::string::npos)
      << outcome.output;
}

// Everything the terminal shows until `wanted` appears (or the time runs out).
std::string read_until(int terminal, std::string& seen, const std::string& wanted, int seconds = 60) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (seen.find(wanted) == std::string::npos && std::chrono::steady_clock::now() < deadline) {
    pollfd ready{terminal, POLLIN, 0};
    if (poll(&ready, 1, 200) <= 0) continue;
    char buffer[4096];
    const ssize_t count = read(terminal, buffer, sizeof buffer);
    if (count <= 0) break;
    seen.append(buffer, static_cast<size_t>(count));
  }
  return seen;
}

void send(int terminal, const std::string& keys) {
  ASSERT_EQ(write(terminal, keys.data(), keys.size()), static_cast<ssize_t>(keys.size()));
}

TEST(DebugTerminal, ReadlinePromptAndLineEditing) {
  const std::string glint = std::string(GLINT_BINARY_DIR) + "/glint";
  int terminal = -1;
  const pid_t child = forkpty(&terminal, nullptr, nullptr, nullptr);
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (chdir(kDataDir.c_str()) != 0) _exit(127);
    setenv("TERM", "xterm", 1);
    execl(glint.c_str(), glint.c_str(), "debug", "phong_wrong_view.html", "--size", "64x64", "--pixel", "40,30",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  std::string seen;
  read_until(terminal, seen, "(glint) ");
  ASSERT_NE(seen.find("(glint) "), std::string::npos) << "no prompt on the terminal:\n" << seen;

  // A typo fixed with Ctrl-A: "rint" becomes "print" once 'p' goes in at the start.
  seen.clear();
  send(terminal, "rint 2.0 * 3.0\x01p\r");
  read_until(terminal, seen, "$1 = ");
  read_until(terminal, seen, "(glint) ");
  EXPECT_NE(seen.find("$1 = 6\r\n"), std::string::npos) << seen;

  // Left arrow three times puts the cursor before "2.0"; '4' makes it 42.
  seen.clear();
  send(terminal, "print 1.0 + 2.0\x1b[D\x1b[D\x1b[D" "4\r");
  read_until(terminal, seen, "$2 = ");
  read_until(terminal, seen, "(glint) ");
  EXPECT_NE(seen.find("$2 = 43\r\n"), std::string::npos) << seen;

  // Up arrow brings back the last line from the history.
  seen.clear();
  send(terminal, "\x1b[A\r");
  read_until(terminal, seen, "$3 = ");
  read_until(terminal, seen, "(glint) ");
  EXPECT_NE(seen.find("$3 = 43\r\n"), std::string::npos) << seen;

  // Ctrl-D leaves, echoing "quit" as gdb does.
  seen.clear();
  send(terminal, "\x04");
  read_until(terminal, seen, "quit");
  EXPECT_NE(seen.find("quit"), std::string::npos) << seen;
  int status = 0;
  waitpid(child, &status, 0);
  close(terminal);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
