#include "tools/grade/discovery.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "tools/grade/fingerprint.h"
#include "tools/grade/function_listings.h"
#include "tools/scene/lowercase.h"

namespace glint::grade {

namespace {

namespace fs = std::filesystem;

constexpr uintmax_t kMaxFileBytes = 4u * 1024u * 1024u;
constexpr size_t kMaxFiles = 2000;

// BOM stripped, CRLF and lone CR turned into LF, as the frontend does for pages.
std::string normalized_text(const std::string& bytes) {
  size_t start = bytes.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  std::string text;
  text.reserve(bytes.size());
  for (size_t i = start; i < bytes.size(); ++i) {
    if (bytes[i] == '\r') {
      text += '\n';
      if (i + 1 < bytes.size() && bytes[i + 1] == '\n') ++i;
    } else if (bytes[i] != '\0') {
      text += bytes[i];
    }
  }
  return text;
}

uint32_t line_at(const std::string& text, size_t byte) {
  return 1 + static_cast<uint32_t>(std::count(text.begin(), text.begin() + static_cast<long>(byte), '\n'));
}

// The stage a shader's text is written for, from what only one stage may write.
bool guess_stage(const std::string& text, const std::string& hint, Stage& stage) {
  std::string name = ascii_lowercase(hint);
  auto ends_with = [&](const char* suffix) {
    const size_t length = std::strlen(suffix);
    return name.size() >= length && name.compare(name.size() - length, length, suffix) == 0;
  };
  bool says_vertex = name.find("vert") != std::string::npos || ends_with("vs") || ends_with("vsh");
  bool says_fragment = name.find("frag") != std::string::npos || ends_with("fs") || ends_with("fsh") ||
                       name.find("pixel") != std::string::npos;
  bool writes_position = text.find("gl_Position") != std::string::npos;
  bool writes_color = text.find("gl_FragColor") != std::string::npos || text.find("gl_FragData") != std::string::npos;
  if (writes_position && !writes_color) stage = Stage::Vertex;
  else if (writes_color && !writes_position) stage = Stage::Fragment;
  else if (says_vertex && !says_fragment) stage = Stage::Vertex;
  else if (says_fragment && !says_vertex) stage = Stage::Fragment;
  else return false;
  return true;
}

std::regex attribute_pattern(const char* name) {
  return std::regex(std::string("\\b") + name + "\\s*=\\s*(\"([^\"]*)\"|'([^']*)'|([^\\s>]+))", std::regex::icase);
}

// The value of the attribute `pattern` (an attribute_pattern) finds in `tag`.
std::string attribute_value(const std::string& tag, const std::regex& pattern) {
  std::smatch match;
  if (!std::regex_search(tag, match, pattern)) return "";
  for (int group = 2; group <= 4; ++group)
    if (match[group].matched) return match[group].str();
  return "";
}

void add_script_blocks(const std::string& text, const std::string& file, Submission& submission);

void add_page_blocks(const std::string& text, const std::string& file, Submission& submission) {
  const std::string folded = ascii_lowercase(text);
  size_t at = 0;
  while ((at = folded.find("<script", at)) != std::string::npos) {
    size_t tag_end = folded.find('>', at);
    if (tag_end == std::string::npos) break;
    std::string tag = text.substr(at, tag_end - at);
    size_t close = folded.find("</script", tag_end);
    if (close == std::string::npos) close = text.size();
    // Compiled once: building a std::regex costs more than reading a page.
    static const std::regex type_pattern = attribute_pattern("type"), id_pattern = attribute_pattern("id");
    std::string type = ascii_lowercase(attribute_value(tag, type_pattern));
    std::string id = attribute_value(tag, id_pattern);
    std::string body = text.substr(tag_end + 1, close - tag_end - 1);
    const bool javascript = type.empty() || type.find("javascript") != std::string::npos || type == "module";
    // A commented-out block is no element; the page never uses it.
    size_t comment = folded.rfind("<!--", at);
    bool commented = comment != std::string::npos && folded.find("-->", comment) > at;
    if (!commented && !javascript) {
      ShaderBlock block;
      const std::string hint = type + " " + id;
      if (guess_stage(body, hint, block.stage)) {
        block.source.file = file;
        block.source.text = body;
        block.source.id = id;
        block.source.first_line = line_at(text, tag_end + 1);
        block.source.first_column = static_cast<uint32_t>(tag_end + 1 - (text.rfind('\n', tag_end) + 1)) + 1;
        // glint's page loader reads .html and .htm, by the script's id.
        block.openable = !id.empty() && !ascii_lowercase(file).ends_with(".xhtml");
        submission.blocks.push_back(std::move(block));
      }
    }
    at = close == text.size() ? close : close + 8;
  }
  // Some pages keep their shaders in template strings of the page's own script.
  if (text.find('`') != std::string::npos) add_script_blocks(text, file, submission);
}

// Shaders in JavaScript: template strings (`…`) that write gl_Position or
// gl_FragColor, named after the variable or key they are assigned to.
void add_script_blocks(const std::string& text, const std::string& file, Submission& submission) {
  size_t at = 0;
  while ((at = text.find('`', at)) != std::string::npos) {
    size_t end = text.find('`', at + 1);
    if (end == std::string::npos) break;
    std::string body = text.substr(at + 1, end - at - 1);
    if (body.find("main") != std::string::npos && body.find("${") == std::string::npos) {
      size_t name_end = at;
      while (name_end > 0 && std::isspace(static_cast<unsigned char>(text[name_end - 1]))) --name_end;
      if (name_end > 0 && (text[name_end - 1] == '=' || text[name_end - 1] == ':' || text[name_end - 1] == '(')) --name_end;
      while (name_end > 0 && (std::isspace(static_cast<unsigned char>(text[name_end - 1])) ||
                              text[name_end - 1] == '\'' || text[name_end - 1] == '"'))
        --name_end;
      size_t name_start = name_end;
      while (name_start > 0 && (std::isalnum(static_cast<unsigned char>(text[name_start - 1])) ||
                                text[name_start - 1] == '_' || text[name_start - 1] == '.' || text[name_start - 1] == '$'))
        --name_start;
      ShaderBlock block;
      std::string id = text.substr(name_start, name_end - name_start);
      if (guess_stage(body, id, block.stage)) {
        block.source.file = file;
        block.source.text = body;
        block.source.id = id;
        block.source.first_line = line_at(text, at + 1);
        block.source.first_column = static_cast<uint32_t>(at + 1 - (text.rfind('\n', at) + 1)) + 1;
        submission.blocks.push_back(std::move(block));
      }
    }
    at = end + 1;
  }
}

const std::set<std::string> kPages = {".html", ".htm", ".xhtml"};
const std::set<std::string> kScripts = {".js", ".mjs"};
const std::set<std::string> kShaders = {".vert", ".frag", ".glsl", ".vs", ".fs", ".vsh", ".fsh", ".shader"};

bool is_read_by_discovery(const fs::path& path) {
  const std::string extension = ascii_lowercase(path.extension().string());
  return kPages.count(extension) || kScripts.count(extension) || kShaders.count(extension);
}

void add_file(const fs::path& path, const std::string& shown, Submission& submission) {
  std::error_code error;
  const uintmax_t size = fs::file_size(path, error);
  if (error) {
    submission.notes.push_back(shown + ": cannot read (" + error.message() + ")");
    return;
  }
  const std::string extension = ascii_lowercase(path.extension().string());
  const std::set<std::string>& pages = kPages;
  const std::set<std::string>& scripts = kScripts;
  if (!is_read_by_discovery(path)) return;
  if (size > kMaxFileBytes) {
    submission.notes.push_back(shown + ": skipped, larger than 4 MiB");
    return;
  }
  std::ifstream stream(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  if (!stream.good() && !stream.eof()) {
    submission.notes.push_back(shown + ": cannot read");
    return;
  }
  std::string text = normalized_text(bytes);
  if (pages.count(extension)) {
    add_page_blocks(text, shown, submission);
  } else if (scripts.count(extension)) {
    add_script_blocks(text, shown, submission);
  } else {
    ShaderBlock block;
    if (!guess_stage(text, path.filename().string(), block.stage)) {
      submission.notes.push_back(shown + ": cannot tell whether it is a vertex or a fragment shader");
      return;
    }
    block.source.file = shown;
    block.source.text = text;
    block.source.id = path.filename().string();
    block.openable = true;
    submission.blocks.push_back(std::move(block));
  }
}

bool glob_match(const std::string& pattern, size_t p, const std::string& text, size_t t) {
  while (p < pattern.size()) {
    if (pattern[p] == '*') {
      for (size_t skip = t; skip <= text.size(); ++skip)
        if (glob_match(pattern, p + 1, text, skip)) return true;
      return false;
    }
    if (t >= text.size() || (pattern[p] != '?' && pattern[p] != text[t])) return false;
    ++p;
    ++t;
  }
  return t == text.size();
}

// Smallest edit distance (with transpositions) between `word` and any substring of `text`.
int substring_distance(const std::string& word, const std::string& text) {
  const size_t m = word.size(), n = text.size();
  std::vector<std::vector<int>> distance(m + 1, std::vector<int>(n + 1, 0));
  for (size_t i = 1; i <= m; ++i) distance[i][0] = static_cast<int>(i);
  for (size_t i = 1; i <= m; ++i)
    for (size_t j = 1; j <= n; ++j) {
      int best = std::min(distance[i - 1][j] + 1, distance[i][j - 1] + 1);
      best = std::min(best, distance[i - 1][j - 1] + (word[i - 1] == text[j - 1] ? 0 : 1));
      if (i > 1 && j > 1 && word[i - 1] == text[j - 2] && word[i - 2] == text[j - 1])
        best = std::min(best, distance[i - 2][j - 2] + 1);
      distance[i][j] = best;
    }
  int best = static_cast<int>(m);
  for (size_t j = 0; j <= n; ++j) best = std::min(best, distance[m][j]);
  return best;
}

struct Candidate {
  const ShaderBlock* vertex = nullptr;
  const ShaderBlock* fragment = nullptr;
  int score = 0;
  // Something that ties the pair to this task rather than another: its ids,
  // a fragment shader named for it, its file, or the function the task asks for.
  bool evidence = false;
};

bool any_match(const std::vector<std::string>& patterns, const std::string& text) {
  for (const std::string& pattern : patterns)
    if (tolerant_match(pattern, text)) return true;
  return false;
}

std::string describe(const ShaderBlock& block) {
  return block.source.file + (block.source.id.empty() || block.source.id == fs::path(block.source.file).filename().string()
                                  ? ""
                                  : "#" + block.source.id);
}

// Varyings a fragment shader declares that the vertex shader does not: a
// pair that does not fit together is probably not meant as one.
int missing_varyings(const std::string& vertex, const std::string& fragment) {
  static const std::regex declaration(R"(\bvarying\s+(?:(?:lowp|mediump|highp)\s+)?\w+\s+(\w+))");
  std::set<std::string> declared;
  for (std::sregex_iterator it(vertex.begin(), vertex.end(), declaration), end; it != end; ++it)
    declared.insert((*it)[1].str());
  int missing = 0;
  for (std::sregex_iterator it(fragment.begin(), fragment.end(), declaration), end; it != end; ++it)
    if (!declared.count((*it)[1].str())) ++missing;
  return missing;
}

// The names of the functions a block defines, as glslang reads them.
void list_block_functions(ShaderBlock& block) {
  MaterialOptions options;
  options.vertex_colors = true;
  for (const FunctionDefinition& function : listed_functions(block.source, block.stage, options).functions)
    block.functions.push_back(function.name);
}

}  // namespace

bool tolerant_match(const std::string& pattern, const std::string& text) {
  const std::string folded_pattern = ascii_lowercase(pattern), folded_text = ascii_lowercase(text);
  if (glob_match(folded_pattern, 0, folded_text, 0)) return true;
  // One literal word between stars may carry a typo.
  std::string word;
  for (char c : folded_pattern)
    if (c != '*') word += c;
  // Digits are never forgiven: "task4" must not match "task2".
  if (word.size() < 5 || word.find_first_of("?0123456789") != std::string::npos) return false;
  if (folded_pattern.front() != '*' || folded_pattern.back() != '*') return false;
  return substring_distance(word, folded_text) <= 1;
}

namespace {

// Every file discovery reads, in a fixed order, with the name it is shown by;
// `visit` gets each file; what cannot be walked goes to `notes`.
template <class Visit>
void walk_submission(const std::vector<std::string>& paths, std::vector<std::string>& notes, Visit visit) {
  size_t files = 0;
  for (const std::string& given : paths) {
    std::error_code error;
    fs::path root(given);
    if (fs::is_directory(root, error)) {
      std::vector<fs::path> found;
      fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, error), end;
      for (; !error && it != end; it.increment(error)) {
        const std::string name = it->path().filename().string();
        // Archive tools' and editors' leftovers hold copies that are not the student's work.
        if (name == "__MACOSX" || name == "node_modules" || (name.size() > 1 && name[0] == '.')) {
          if (it->is_directory(error)) it.disable_recursion_pending();
          continue;
        }
        if (it->is_regular_file(error)) found.push_back(it->path());
        if (found.size() > kMaxFiles) break;
      }
      // Directory order is the file system's; sort so every run sees the same order.
      std::sort(found.begin(), found.end());
      for (const fs::path& path : found) {
        if (++files > kMaxFiles) break;
        visit(path, fs::relative(path, root, error).string());
      }
    } else if (fs::is_regular_file(root, error)) {
      visit(root, root.filename().string());
    } else {
      notes.push_back(given + ": no such file or folder");
    }
  }
}

}  // namespace

std::string submission_fingerprint(const std::vector<std::string>& paths) {
  std::vector<std::string> notes;
  uint64_t hash = kHashSeed;
  walk_submission(paths, notes, [&](const fs::path& path, const std::string& shown) {
    if (!is_read_by_discovery(path)) return;
    std::ifstream stream(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
    hash = hash_bytes(hash_bytes(hash, shown + '\0' + std::to_string(bytes.size()) + '\0'), bytes);
  });
  for (const std::string& note : notes) hash = hash_bytes(hash, note);
  return hex_hash(hash);
}

Submission discover_submission(const std::vector<std::string>& paths) {
  Submission submission;
  submission.paths = paths;
  if (!paths.empty()) submission.name = fs::path(paths.front()).lexically_normal().filename().string();
  if (submission.name.empty() && !paths.empty())
    submission.name = fs::path(paths.front()).lexically_normal().parent_path().filename().string();
  walk_submission(paths, submission.notes,
                  [&](const fs::path& path, const std::string& shown) { add_file(path, shown, submission); });
  for (ShaderBlock& block : submission.blocks) list_block_functions(block);
  return submission;
}

namespace {

// The candidates of one task: every pair a page (or two one-stage files)
// makes, scored by how well its ids, file and functions fit the task.
std::vector<Candidate> task_candidates(const Submission& submission, const Task& task) {
  std::map<std::string, std::pair<int, int>> stages_of_file;  // vertex blocks, fragment blocks
  for (const ShaderBlock& block : submission.blocks)
    (block.stage == Stage::Vertex ? stages_of_file[block.source.file].first : stages_of_file[block.source.file].second)++;
  auto one_stage = [&](const std::string& file) {
    const auto& [vertices, fragments] = stages_of_file[file];
    return vertices == 0 || fragments == 0;
  };
  std::vector<Candidate> candidates;
  const FindRules& rules = task.find;
  for (const ShaderBlock& vertex : submission.blocks) {
    if (vertex.stage != Stage::Vertex) continue;
    for (const ShaderBlock& fragment : submission.blocks) {
      if (fragment.stage != Stage::Fragment) continue;
      // A page that holds both stages pairs them with each other only.
      const bool same_file = vertex.source.file == fragment.source.file;
      if (!same_file && !(one_stage(vertex.source.file) && one_stage(fragment.source.file))) continue;
      Candidate candidate;
      candidate.vertex = &vertex;
      candidate.fragment = &fragment;
      const std::string& vertex_id = vertex.source.id;
      const std::string& fragment_id = fragment.source.id;
      for (const auto& [want_vertex, want_fragment] : rules.id_pairs)
        if (ascii_lowercase(want_vertex) == ascii_lowercase(vertex_id) && ascii_lowercase(want_fragment) == ascii_lowercase(fragment_id)) {
          candidate.score += 40;
          candidate.evidence = true;
        }
      if (any_match(rules.vertex_patterns, vertex_id)) candidate.score += 10;
      if (any_match(rules.fragment_patterns, fragment_id)) {
        candidate.score += 10;
        candidate.evidence = true;
      }
      if (any_match(rules.avoid_patterns, vertex_id)) candidate.score -= 6;
      if (any_match(rules.avoid_patterns, fragment_id)) candidate.score -= 6;
      if (any_match(rules.file_patterns, vertex.source.file)) candidate.score += 5;
      if (any_match(rules.file_patterns, fragment.source.file)) {
        candidate.score += 5;
        candidate.evidence = true;
      }
      for (const std::string& function : rules.functions) {
        bool defined = false;
        for (const ShaderBlock* block : {&vertex, &fragment})
          for (const std::string& name : block->functions) defined = defined || tolerant_match(function, name);
        if (defined) {
          candidate.score += 8;
          candidate.evidence = true;
          break;
        }
      }
      if (same_file) candidate.score += 2;
      // One-stage files side by side (task3/blinn.vert with task3/blinn.frag) belong together.
      if (!same_file && fs::path(vertex.source.file).parent_path() == fs::path(fragment.source.file).parent_path())
        candidate.score += 1;
      candidate.score -= 4 * missing_varyings(vertex.source.text, fragment.source.text);
      if (candidate.evidence) candidates.push_back(candidate);
    }
  }
  // A task with no find rules takes a submission's only pair.
  const bool no_rules = rules.id_pairs.empty() && rules.vertex_patterns.empty() && rules.fragment_patterns.empty() &&
                        rules.file_patterns.empty() && rules.functions.empty();
  if (candidates.empty() && no_rules) {
    const ShaderBlock *vertex = nullptr, *fragment = nullptr;
    size_t vertices = 0, fragments = 0;
    for (const ShaderBlock& block : submission.blocks) {
      if (block.stage == Stage::Vertex) {
        vertex = &block;
        ++vertices;
      } else {
        fragment = &block;
        ++fragments;
      }
    }
    if (vertices == 1 && fragments == 1) {
      Candidate only;
      only.vertex = vertex;
      only.fragment = fragment;
      candidates.push_back(only);
    }
  }
  return candidates;
}

std::string describe_pair(const Candidate& candidate) {
  std::string text = "graded " + describe(*candidate.vertex) + " with " + describe(*candidate.fragment);
  if (candidate.vertex->source.file != candidate.fragment->source.file)
    text += " (from two files: " + candidate.vertex->source.file + " and " + candidate.fragment->source.file +
            " each hold one stage)";
  return text;
}

}  // namespace

std::vector<PairChoice> choose_pairs(const Submission& submission, const std::vector<Task>& tasks) {
  std::vector<PairChoice> choices(tasks.size());
  struct Scored {
    size_t task;
    Candidate candidate;
    size_t order;
  };
  std::vector<Scored> all;
  std::vector<size_t> candidate_count(tasks.size(), 0);
  for (size_t t = 0; t < tasks.size(); ++t)
    for (const Candidate& candidate : task_candidates(submission, tasks[t])) {
      all.push_back({t, candidate, all.size()});
      ++candidate_count[t];
    }
  // The best fits first; a pair earns points in one task only, the one it fits best.
  std::stable_sort(all.begin(), all.end(), [](const Scored& a, const Scored& b) { return a.candidate.score > b.candidate.score; });
  std::set<std::pair<const ShaderBlock*, const ShaderBlock*>> used;
  std::map<std::pair<const ShaderBlock*, const ShaderBlock*>, size_t> taken_by;
  for (const Scored& scored : all) {
    const auto key = std::make_pair(scored.candidate.vertex, scored.candidate.fragment);
    PairChoice& choice = choices[scored.task];
    if (choice.found || used.count(key)) continue;
    used.insert(key);
    taken_by[key] = scored.task;
    choice.found = true;
    choice.pair.vertex = scored.candidate.vertex->source;
    choice.pair.fragment = scored.candidate.fragment->source;
    choice.openable = scored.candidate.vertex->openable && scored.candidate.fragment->openable;
    choice.explanation = describe_pair(scored.candidate);
    if (candidate_count[scored.task] > 1)
      choice.explanation += " (best of " + std::to_string(candidate_count[scored.task]) + " pairs)";
  }
  for (size_t t = 0; t < tasks.size(); ++t) {
    if (choices[t].found) continue;
    const Task& task = tasks[t];
    size_t vertex = 0, fragment = 0;
    for (const ShaderBlock& block : submission.blocks) (block.stage == Stage::Vertex ? vertex : fragment)++;
    std::string ids;
    for (const ShaderBlock& block : submission.blocks) ids += (ids.empty() ? "" : ", ") + describe(block);
    std::string wanted;
    for (const std::string& pattern : task.find.fragment_patterns) wanted += (wanted.empty() ? "" : " ") + pattern;
    for (const std::string& function : task.find.functions) wanted += " " + function + "()";
    std::string taken;
    for (const Scored& scored : all)
      if (scored.task == t) {
        const auto key = std::make_pair(scored.candidate.vertex, scored.candidate.fragment);
        if (taken_by.count(key))
          taken = "; " + describe(*scored.candidate.vertex) + " with " + describe(*scored.candidate.fragment) +
                  " fits " + tasks[taken_by[key]].name + " better and is graded there";
        break;
      }
    choices[t].explanation = "no shader pair found for " + task.name + ": looked for a fragment shader named " + wanted +
                             "; the submission has " + std::to_string(vertex) + " vertex and " + std::to_string(fragment) +
                             " fragment shaders" + (ids.empty() ? "" : " (" + ids + ")") + taken;
  }
  return choices;
}

}  // namespace glint::grade
