// Finding a task's shaders in what a student handed in: pages with several
// shader pairs, ids with typos, .js files with shaders in template strings,
// separate .vert/.frag files, unpacked archives with nested folders.
#pragma once

#include <string>
#include <vector>

#include "tools/grade/assignment.h"
#include "frontend/frontend.h"

namespace glint::grade {

struct ShaderBlock {
  ShaderSource source;  // file is the path relative to the submission
  Stage stage = Stage::Vertex;
  std::vector<std::string> functions;  // names of the functions it defines, from the frontend
  // glint's commands can load it by its file (and id): a shader file, or a
  // page's <script> with an id; not a JavaScript template string.
  bool openable = false;
};

struct Submission {
  std::string name;                 // folder or page name, for reports
  std::vector<std::string> paths;   // what the user gave
  std::vector<ShaderBlock> blocks;  // every shader found, in file order
  std::vector<std::string> notes;   // files that could not be read, and why
};

// Reads every page, script and shader file under the given paths. Never
// throws for a bad file; it is listed in `notes`.
Submission discover_submission(const std::vector<std::string>& paths);

struct PairChoice {
  bool found = false;
  ShaderPair pair;
  std::string explanation;  // which shaders were chosen and why, or why none
  bool openable = false;    // both blocks are: trace and debug can load the pair
};

// The pair of each task, by its find rules, for all tasks at once: a page
// that holds both stages pairs them with each other only (two files pair
// only when each holds one stage), and a pair goes to the one task it fits
// best. One choice per task, in the tasks' order.
std::vector<PairChoice> choose_pairs(const Submission& submission, const std::vector<Task>& tasks);

// A hash of every file discovery reads under `paths` (names, sizes and
// bytes) and of what it could not read: equal hashes, the same submission.
std::string submission_fingerprint(const std::vector<std::string>& paths);

// Case-insensitive glob with '*' and '?' that forgives one typo in a word of
// five or more letters (e.g. "gouraud" matches "gourard").
bool tolerant_match(const std::string& pattern, const std::string& text);

}  // namespace glint::grade
