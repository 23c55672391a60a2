// glint grade package: an assignment made ready to be graded elsewhere,
// with glint's own source so that it is built where it runs. For
// Gradescope, an autograder zip (setup.sh, run_autograder, the assignment
// and its references, glint); for GitHub Classroom, a workflow and its
// grading script in a template repository. The scripts are the templates
// in glint's scripts/autograder/.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "tools/grade/assignment.h"

namespace glint::grade {

// What cannot be packaged, and why; `what()` is one line. Exit code 2.
class PackageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// glint's source folder: `given`, or, when empty, the checkout this glint
// program was built in (a folder above it). Throws PackageError.
std::string find_glint_source(const std::string& given);

struct PackageSummary {
  size_t assignment_files = 0, source_files = 0;
  std::vector<std::string> notes;  // what a teacher should know before uploading
};

// Writes Gradescope's autograder zip to `zip_path`.
PackageSummary write_gradescope_package(const Assignment& assignment, const std::string& source,
                                        const std::string& zip_path);

// Writes .github/workflows/classroom.yml and .github/classroom/ (grade.sh,
// the assignment, glint's source) into the repository folder `folder`.
PackageSummary write_github_classroom_package(const Assignment& assignment, const std::string& source,
                                              const std::string& folder);

}  // namespace glint::grade
