// An assignment file for `glint grade`: the tasks, the reference shaders, how
// to find each task's shaders in a student's submission, the scenes to draw
// and the checks that give points.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "runtime/threejs/scene_loader.h"

namespace glint::grade {

// A malformed or unreadable assignment file; `what()` is one line. Exit code 2.
class AssignmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where a reference's shaders are: a page with two script ids, or two files.
struct ReferenceShaders {
  std::string name;
  std::string page;            // absolute path, or empty
  std::string vertex_id, fragment_id;
  std::string vertex_file, fragment_file;  // absolute paths when not from a page
  std::string shared_id;  // a block of the page put in front of both shaders (declarations, functions); may be empty
};

// What to draw: the lecture scene at a frame, or its variations.
struct SceneSpec {
  std::string name;
  int frame = 0;
  // The grader always places the camera, and hands it to the shaders.
  LectureVariation lecture{.camera_position = glm::vec3(0.0f, 0.0f, 5.0f)};
};

struct Argument {
  std::string type;  // "float", "vec3", …
  std::string name;  // the lecture's parameter name: C, L, N, V, …
  std::string kind;  // "color" (in [0,1]), "direction" (unit vector), "scalar" (in [0,1])
};

enum class CheckKind {
  Compiles,        // the browser compiles both shaders (WebGL 1's rules included)
  Image,           // the image against the accepted set (or the check's references)
  Function,        // a function against the same function of a reference
  Reflection,      // the reflection function is one of the task's models, any coefficients
  Coefficients,    // ... with the lecture's hint coefficients
  Vectors,         // N, L and V where main calls it, in an accepted convention
  PerFragment,     // the colour is computed per fragment (Phong shading)
  PerVertex,       // the colour is computed per vertex (Gouraud shading)
  DistinctColors,  // a few flat colours cover the object
  Quantization,    // the reflection is quantized into flat bands (toon)
  FollowsDiffuse,  // the bands follow the diffuse term N·L
};

struct Check {
  std::string name;
  CheckKind kind = CheckKind::Image;
  double points = 1;
  std::string feedback;    // shown when the check fails
  std::string visibility = "visible";
  // Image and property checks.
  std::string scene;
  std::vector<std::string> references;  // accepted references, best match counts; empty: the task's
  int tolerance = 4;                    // levels counted as agreeing
  double min_within = 0;                // fraction of pixels within `tolerance`
  double min_psnr = 0;
  double min_ssim = 0;
  double max_coverage_mismatch = 1;
  // DistinctColors: at most this many distinct colours on covered pixels.
  int max_colors = 0;
  // Function checks.
  std::string function;
  std::string return_type;
  std::vector<Argument> arguments;
  int samples = 256;
  double function_tolerance = 2e-3;
};

// How to find a task's shaders in a submission; every rule is tolerant of
// case and of small typos.
struct FindRules {
  std::vector<std::pair<std::string, std::string>> id_pairs;  // exact ids first
  std::vector<std::string> vertex_patterns, fragment_patterns;  // globs on script ids and file names
  std::vector<std::string> file_patterns;                       // globs on file paths
  std::vector<std::string> avoid_patterns;                      // ids that belong to another task
  std::vector<std::string> functions;                           // functions the pair should define
};

// The lecture's coefficients for a model, as its hint gives them.
struct HintCoefficients {
  double ka = 0, kd = 0, ks = 0, n = 0;
};

struct Task {
  std::string id, name;
  std::string reference;  // the reference of image and function checks without `models`
  FindRules find;
  // The accepted set: the reflection models, the shading ("per_vertex",
  // "per_fragment" or "either") and the view vectors ("eye": normalize(-p),
  // "camera": normalize(cameraPosition - p)) a teacher accepts.
  std::vector<std::string> models;
  std::string shading = "either";
  std::vector<std::string> views = {"eye", "camera"};
  std::map<std::string, HintCoefficients> hint;  // by model; empty: coefficients are the student's choice
  std::vector<Check> checks;
  double max_score() const;
};

// What one submission may take, enforced on the child process that grades
// it; a check that reaches a limit says which one, by its key in [limits].
struct Limits {
  int width = 160, height = 160;
  uint64_t step_budget = 5'000'000;
  double check_seconds = 20;        // wall clock per check (check_seconds)
  double submission_seconds = 600;  // wall clock for all of a submission's checks (submission_seconds)
  uint64_t memory_megabytes = 2048; // address space of the child (memory_mb)
  uint64_t output_kilobytes = 4096; // feedback and images a submission's results may hold (output_kb)
};

struct Assignment {
  std::string path, name;
  Limits limits;
  std::map<std::string, ReferenceShaders> references;
  // The pair that draws any answer of an accepted set (reference.html's accepted.vert/.frag).
  ReferenceShaders accepted;
  std::map<std::string, SceneSpec> scenes;
  std::vector<Task> tasks;
  double max_score() const;
  size_t check_count() const;
};

// The files an assignment is made of: itself and its reference pages or shaders.
std::vector<std::string> assignment_files(const Assignment& assignment);

// Reads TOML (or JSON, by extension .json). Paths are relative to the file.
// Throws AssignmentError naming the file and the offending key.
Assignment load_assignment(const std::string& path);

}  // namespace glint::grade
