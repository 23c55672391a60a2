#include "tools/grade/package.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <sys/stat.h>

#include "tools/grade/fingerprint.h"
#include "tools/grade/zip_archive.h"

namespace glint::grade {

namespace {

namespace fs = std::filesystem;

struct PackageFile {
  std::string name;  // relative, with '/'
  std::string bytes;
  bool executable = false;
};

// What building glint needs of its source: the top-level CMakeLists.txt and these folders.
const char* const kSourceFolders[] = {"bench", "cli", "frontend", "interp", "runtime", "scripts", "tools"};

bool is_glint_source(const fs::path& folder) {
  std::error_code error;
  return fs::is_regular_file(folder / "CMakeLists.txt", error) &&
         read_file_bytes((folder / "CMakeLists.txt").string()).find("project(glint") != std::string::npos &&
         fs::is_regular_file(folder / "scripts" / "autograder" / "run_autograder", error);
}

bool is_executable(const fs::path& path) {
  struct stat status {};
  return ::stat(path.c_str(), &status) == 0 && (status.st_mode & S_IXUSR);
}

std::vector<PackageFile> source_files(const std::string& source) {
  std::vector<fs::path> found = {fs::path(source) / "CMakeLists.txt"};
  for (const char* folder : kSourceFolders) {
    std::error_code error;
    fs::recursive_directory_iterator it(fs::path(source) / folder, error), end;
    for (; !error && it != end; it.increment(error)) {
      const std::string name = it->path().filename().string();
      // Editors' and tools' hidden files are no part of the source.
      if (!name.empty() && name[0] == '.') {
        if (it->is_directory(error)) it.disable_recursion_pending();
        continue;
      }
      if (it->is_regular_file(error)) found.push_back(it->path());
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<PackageFile> files;
  for (const fs::path& path : found)
    files.push_back({"glint/" + path.lexically_relative(source).generic_string(), read_file_bytes(path.string()),
                     is_executable(path)});
  return files;
}

// The assignment's files, below "assignment/" as they lie around the assignment file.
std::vector<PackageFile> assignment_package_files(const Assignment& assignment) {
  std::vector<PackageFile> files;
  const fs::path folder = fs::absolute(assignment.path).parent_path();
  for (const std::string& path : assignment_files(assignment)) {
    const fs::path relative = fs::absolute(path).lexically_normal().lexically_relative(folder);
    if (relative.empty() || *relative.begin() == "..")
      throw PackageError("'" + path + "' lies outside the assignment's folder (" + folder.string() +
                         "); the package holds that folder only: move it in and name it relative to the assignment");
    std::error_code error;
    if (!fs::is_regular_file(path, error)) throw PackageError("cannot read '" + path + "', which the assignment names");
    files.push_back({"assignment/" + relative.generic_string(), read_file_bytes(path), false});
  }
  return files;
}

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// A template of scripts/autograder/ with @ASSIGNMENT@ (the assignment file below assignment/) and
// @MAX_SCORE@ filled in.
std::string filled_template(const std::string& source, const std::string& name, const Assignment& assignment) {
  const fs::path path = fs::path(source) / "scripts" / "autograder" / name;
  std::error_code error;
  if (!fs::is_regular_file(path, error)) throw PackageError("glint's source lacks '" + path.string() + "'");
  std::string text = read_file_bytes(path.string());
  const std::map<std::string, std::string> values = {
      {"@ASSIGNMENT@", fs::path(assignment.path).filename().string()},
      {"@MAX_SCORE@", number_text(assignment.max_score())}};
  for (const auto& [key, value] : values)
    for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size()))
      text.replace(at, key.size(), value);
  return text;
}

void check_script_safe(const Assignment& assignment) {
  // The file's name is written into shell scripts between double quotes.
  const std::string name = fs::path(assignment.path).filename().string();
  if (name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") != std::string::npos)
    throw PackageError("the assignment file's name '" + name +
                       "' has characters the scripts cannot quote safely; rename it with letters, digits, '.', '_' and '-'");
}

void write_file(const fs::path& path, const std::string& bytes, bool executable) {
  fs::create_directories(path.parent_path());
  {
    std::ofstream stream(path, std::ios::binary | std::ios::trunc);
    stream << bytes;
    if (!stream) throw PackageError("cannot write '" + path.string() + "'");
  }
  fs::permissions(path, executable ? fs::perms(0755) : fs::perms(0644), fs::perm_options::replace);
}

}  // namespace

std::string find_glint_source(const std::string& given) {
  if (!given.empty()) {
    if (!is_glint_source(given))
      throw PackageError("'" + given + "' is not glint's source folder (CMakeLists.txt with project(glint), scripts/autograder/)");
    return fs::absolute(given).lexically_normal().string();
  }
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  for (fs::path folder = program.parent_path(); !error && !folder.empty(); folder = folder.parent_path()) {
    if (is_glint_source(folder)) return folder.string();
    if (folder == folder.root_path()) break;
  }
  throw PackageError("cannot find glint's source folder above this program (" + program.string() +
                     "): give --source DIR, the checkout glint is built from");
}

PackageSummary write_gradescope_package(const Assignment& assignment, const std::string& source,
                                        const std::string& zip_path) {
  check_script_safe(assignment);
  const std::vector<PackageFile> assignment_part = assignment_package_files(assignment);
  const std::vector<PackageFile> source_part = source_files(source);
  ZipArchive zip;
  // Gradescope wants both scripts at the root of the zip.
  zip.add("setup.sh", filled_template(source, "setup.sh", assignment), true);
  zip.add("run_autograder", filled_template(source, "run_autograder", assignment), true);
  for (const std::vector<PackageFile>* part : {&assignment_part, &source_part})
    for (const PackageFile& file : *part) zip.add(file.name, file.bytes, file.executable);
  const std::string bytes = zip.bytes();
  std::error_code error;
  if (fs::path(zip_path).has_parent_path()) fs::create_directories(fs::path(zip_path).parent_path(), error);
  write_file(zip_path, bytes, false);
  PackageSummary summary;
  summary.assignment_files = assignment_part.size();
  summary.source_files = source_part.size();
  summary.notes.push_back("upload " + zip_path + " as a Gradescope programming assignment's autograder; its setup.sh "
                          "installs glint's packages with apt, named as on Debian 12 where glint is tested, and builds glint");
  return summary;
}

PackageSummary write_github_classroom_package(const Assignment& assignment, const std::string& source,
                                              const std::string& folder) {
  check_script_safe(assignment);
  const std::vector<PackageFile> assignment_part = assignment_package_files(assignment);
  const std::vector<PackageFile> source_part = source_files(source);
  const fs::path classroom = fs::path(folder) / ".github" / "classroom";
  std::error_code error;
  // Copies of an earlier package go first, so no stale file is left behind.
  fs::remove_all(classroom / "assignment", error);
  fs::remove_all(classroom / "glint", error);
  for (const std::vector<PackageFile>* part : {&assignment_part, &source_part})
    for (const PackageFile& file : *part) write_file(classroom / file.name, file.bytes, file.executable);
  write_file(classroom / "grade.sh", filled_template(source, "grade.sh", assignment), true);
  write_file(fs::path(folder) / ".github" / "workflows" / "classroom.yml",
             filled_template(source, "classroom.yml", assignment), false);
  PackageSummary summary;
  summary.assignment_files = assignment_part.size();
  summary.source_files = source_part.size();
  summary.notes.push_back("commit .github/ to the assignment's template repository; every student's push runs glint grade and reports the points");
  summary.notes.push_back("students can read .github/classroom/assignment/ (its references too): keep solutions out of what it holds");
  return summary;
}

}  // namespace glint::grade
