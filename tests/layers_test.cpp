// The layout's one direction, read from every #include of the source tree:
// cli → tools → runtime → interp ← frontend, with runtime/'s root below
// threejs/ below pipeline/, reference/ beside them and used by nothing in
// runtime/, the tools ordered among themselves, and glslang in frontend/ only.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = GLINT_SOURCE_DIR;

// The layer of a file or include path: its folder, with runtime/'s and
// tools/' subfolders told apart ("runtime" is runtime/'s root headers).
std::string layer_of(const std::string& path) {
  const size_t slash = path.find('/');
  if (slash == std::string::npos) return "";
  const std::string top = path.substr(0, slash);
  if (top != "runtime" && top != "tools") return top;
  const size_t next = path.find('/', slash + 1);
  if (next == std::string::npos) return top;
  return top + "/" + path.substr(slash + 1, next - slash - 1);
}

// What each layer may include besides itself.
const std::map<std::string, std::set<std::string>>& allowed() {
  static const std::map<std::string, std::set<std::string>> rules = [] {
    std::map<std::string, std::set<std::string>> r;
    const std::set<std::string> runtime_all = {"interp", "runtime", "runtime/threejs", "runtime/pipeline",
                                               "runtime/reference"};
    r["interp"] = {};
    r["frontend"] = {"interp"};
    r["runtime"] = {"interp"};
    r["runtime/threejs"] = {"interp", "runtime"};
    r["runtime/pipeline"] = {"interp", "runtime", "runtime/threejs"};
    r["runtime/reference"] = {"interp", "runtime", "runtime/threejs", "runtime/pipeline"};
    std::set<std::string> below_tools = runtime_all;
    below_tools.insert("frontend");
    // The tools, lowest first: each may include those before it.
    const std::vector<std::vector<std::string>> tool_ranks = {
        {"tools/scene"}, {"tools/invocation", "tools/conform"}, {"tools/trace", "tools/show"},
        {"tools/debug", "tools/diff", "tools/check", "tools/grade", "tools/bench"}, {"tools/view", "tools/dap"}};
    std::set<std::string> lower = below_tools;
    for (const std::vector<std::string>& rank : tool_ranks) {
      for (const std::string& tool : rank) r[tool] = lower;
      for (const std::string& tool : rank) lower.insert(tool);
    }
    std::set<std::string> tools;
    for (const auto& rank : tool_ranks) tools.insert(rank.begin(), rank.end());
    r["cli"] = tools;
    std::set<std::string> everything = lower;
    r["tests"] = everything;
    r["bench"] = everything;
    return r;
  }();
  return rules;
}

struct Include {
  std::string file, included;
  int line = 0;
};

std::vector<Include> includes_of_tree(std::vector<std::string>& glslang_users) {
  std::vector<Include> found;
  const std::regex quoted(R"(^\s*#\s*include\s+"([^"]+)\")");
  const std::regex glslang(R"(^\s*#\s*include\s+<glslang/)");
  for (const char* top : {"interp", "frontend", "runtime", "tools", "cli", "tests", "bench"}) {
    for (const fs::directory_entry& entry : fs::recursive_directory_iterator(kRoot / top)) {
      const std::string extension = entry.path().extension().string();
      if (!entry.is_regular_file() || (extension != ".cpp" && extension != ".h" && extension != ".def")) continue;
      if (entry.path().string().find("node_modules") != std::string::npos) continue;
      const std::string relative = fs::relative(entry.path(), kRoot).generic_string();
      std::ifstream in(entry.path());
      std::string text;
      for (int line = 1; std::getline(in, text); ++line) {
        std::smatch match;
        if (std::regex_search(text, match, quoted)) found.push_back({relative, match[1].str(), line});
        if (std::regex_search(text, glslang)) glslang_users.push_back(relative);
      }
    }
  }
  return found;
}

TEST(Layers, EveryIncludePointsDownOrAcross) {
  std::vector<std::string> glslang_users;
  const std::vector<Include> includes = includes_of_tree(glslang_users);
  ASSERT_GT(includes.size(), 300u);
  int checked = 0;
  for (const Include& include : includes) {
    const std::string from = layer_of(include.file), to = layer_of(include.included);
    if (to.empty()) continue;  // a bare name is a neighbour in the same folder
    ++checked;
    if (from == to) continue;
    const auto rule = allowed().find(from);
    ASSERT_NE(rule, allowed().end()) << include.file << " is in no known layer";
    EXPECT_TRUE(rule->second.count(to) != 0)
        << include.file << ":" << include.line << " includes " << include.included << ": " << from
        << " may not include " << to;
  }
  EXPECT_GT(checked, 300);
  for (const std::string& user : glslang_users) {
    EXPECT_EQ(layer_of(user), "frontend") << user << " includes glslang; only frontend/ may";
  }
  EXPECT_FALSE(glslang_users.empty());
}

// The rules themselves hold the direction: a sample of includes that would
// point up is refused.
TEST(Layers, IncludesThatPointUpAreRefused) {
  const auto refused = [](const std::string& from, const std::string& to) {
    const auto rule = allowed().find(layer_of(from));
    return rule == allowed().end() || rule->second.count(layer_of(to)) == 0;
  };
  EXPECT_TRUE(refused("interp/executor.cpp", "runtime/scene.h"));
  EXPECT_TRUE(refused("runtime/scene.h", "runtime/pipeline/render.h"));
  EXPECT_TRUE(refused("runtime/pipeline/render.cpp", "runtime/reference/reference_driver.h"));
  EXPECT_TRUE(refused("runtime/threejs/uniforms.cpp", "runtime/pipeline/vertex_stage.h"));
  EXPECT_TRUE(refused("runtime/compare.cpp", "frontend/frontend.h"));
  EXPECT_TRUE(refused("cli/trace_command.cpp", "interp/trace.h"));
  EXPECT_TRUE(refused("cli/render_command.cpp", "runtime/pipeline/render.h"));
  EXPECT_TRUE(refused("tools/scene/scene_input.cpp", "tools/invocation/invocation.h"));
  EXPECT_TRUE(refused("tools/invocation/invocation.cpp", "tools/debug/session.h"));
  EXPECT_FALSE(refused("tools/debug/session.cpp", "tools/trace/trace_format.h"));
  EXPECT_FALSE(refused("runtime/reference/gl_draw.cpp", "runtime/threejs/uniforms.h"));
}

}  // namespace
