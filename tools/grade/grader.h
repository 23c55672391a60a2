// Grading one submission: choosing each task's shaders, compiling them once,
// and running the task's checks in order, each giving points and feedback.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tools/grade/accepted_set.h"
#include "tools/grade/assignment.h"
#include "tools/grade/discovery.h"
#include "tools/grade/frames.h"
#include "tools/grade/vector_check.h"

namespace glint::grade {

struct CheckImage {
  std::string caption;  // "submission", "reference", "difference"
  std::string path;     // relative to the submission's output folder
};

// What a check took, measured by the process that ran it; negative: not known.
struct CheckUsage {
  double seconds = -1;           // wall clock
  double memory_megabytes = -1;  // the grading process's peak address space so far, which limits.memory_mb caps
  double output_kilobytes = -1;  // its feedback and images
  bool output_cut = false;       // feedback or images left out to keep within limits.output_kb
};

struct CheckOutcome {
  size_t index = 0;     // position among all the assignment's checks
  std::string task_id, task_name, name;
  double score = 0, max_score = 0;
  std::string status;   // passed, failed, timed out, out of memory, output limit, crashed
  std::string output;   // feedback text
  std::string visibility = "visible";
  std::vector<CheckImage> images;
  std::vector<PixelNote> pixels;  // the pixels (image coordinates) or vertices the feedback names
  CheckUsage usage;
};

// Reference frames by reference and scene: drawn once, kept in memory and,
// when `folder` is set, in files every child process of a batch reads.
class ReferenceFrames {
 public:
  // `read_files`: trust frames already in `folder` (a child of a batch);
  // otherwise draw them afresh and write them there.
  ReferenceFrames(const Assignment& assignment, std::string folder, bool read_files);
  const Framebuffer& get(const std::string& reference, const std::string& scene);
  const ShaderPair& sources(const std::string& reference);
  // Draws every frame the checks need (the batch parent does this once).
  void prepare_all();

 private:
  const Assignment& assignment_;
  std::string folder_;
  bool read_files_;
  std::map<std::string, ShaderPair> sources_;
  std::map<std::string, Framebuffer> frames_;
};

class SubmissionGrader {
 public:
  // `image_folder`: where images of failed checks go (absolute); empty writes none.
  // `choices`: each task's pair, chosen for all tasks at once (choose_pairs).
  SubmissionGrader(const Assignment& assignment, const Submission& submission, std::vector<PairChoice> choices,
                   ReferenceFrames& references, std::string image_folder);
  ~SubmissionGrader();
  // Runs checks from `first_index` on; `before` is told each check's index
  // before it runs, `after` gets its outcome.
  void run(size_t first_index, const std::function<void(size_t)>& before,
           const std::function<void(const CheckOutcome&)>& after);

 private:
  struct TaskState;
  TaskState& state_of(const Task& task);
  CheckOutcome run_check(const Task& task, const Check& check, size_t index);
  const DrawnFrame& student_frame(TaskState& state, const std::string& scene);
  void write_images(CheckOutcome& outcome, const Framebuffer& student, const Framebuffer& reference);
  // The checks by kind; each fills `outcome` (score, status, output).
  void image_check(const Task& task, const Check& check, TaskState& state, CheckOutcome& outcome);
  void reference_image_check(const Check& check, TaskState& state, CheckOutcome& outcome);
  void function_check(const Check& check, TaskState& state, CheckOutcome& outcome);
  void shading_check(const Task& task, const Check& check, TaskState& state, CheckOutcome& outcome);
  void vectors_check(const Task& task, const Check& check, TaskState& state, CheckOutcome& outcome);
  void toon_check(const Task& task, const Check& check, TaskState& state, CheckOutcome& outcome);
  const ReflectionAnalysis& analysis(const Task& task, const Check& check, TaskState& state);
  // The coefficients of `model` that its answers are drawn with: the
  // student's function's, else fitted to the student's image of `scene`.
  AcceptedAnswer answer_for(const Task& task, TaskState& state, const std::string& model, bool per_vertex,
                            bool camera_view, const std::string& scene);

  const Assignment& assignment_;
  const Submission& submission_;
  std::vector<PairChoice> choices_;
  ReferenceFrames& references_;
  AcceptedDrawer accepted_;
  std::string image_folder_;
  std::map<std::string, std::unique_ptr<TaskState>> states_;
};

// Outcomes for checks that never ran (the child was stopped), with the reason.
CheckOutcome unrun_outcome(const Assignment& assignment, size_t index, const std::string& status,
                           const std::string& reason);

}  // namespace glint::grade
