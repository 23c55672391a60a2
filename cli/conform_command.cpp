// glint conform: runs dEQP shader-library .test files through the
// interpreter and reports what fails, as text or JSON; -q leaves out the
// skipped cases.
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "tools/conform/case_runner.h"

namespace glint {

namespace {

struct ConformCommand {
  std::vector<std::string> files;
  std::string filter;
  bool json = false;
  bool quiet = false;
  ConformOptions options;

  int run() {
    int passed = 0, failed = 0, skipped = 0;
    nlohmann::json report = {{"files", nlohmann::json::array()},
                             {"failures", nlohmann::json::array()},
                             {"skips", nlohmann::json::array()}};
    for (const std::string& path : files) {
      const FileResult file = run_deqp_file(path, filter, options);
      passed += file.passed;
      failed += file.failed;
      skipped += file.skipped;
      report["files"].push_back(
          {{"file", file.file}, {"passed", file.passed}, {"failed", file.failed}, {"skipped", file.skipped}});
      for (const CaseResult& result : file.cases) {
        if (result.status == CaseStatus::Pass) continue;
        const bool failure = result.status == CaseStatus::Fail;
        if (json) {
          report[failure ? "failures" : "skips"].push_back(
              {{"file", file.file}, {"case", result.name}, {"reason", result.reason}});
        } else if (failure || !quiet) {
          std::cout << (failure ? "FAIL " : "SKIP ") << file.file << ": " << result.name << ": " << result.reason
                    << "\n";
        }
      }
    }
    if (!filter.empty() && passed + failed + skipped == 0) {
      const std::string stem = std::filesystem::path(files.front()).stem().string();
      throw UsageError("--filter '" + filter + "' matches no case of the " +
                       (files.size() == 1 ? std::string("file") : std::to_string(files.size()) + " files") +
                       "; it is matched against group.case and FILE.group.case, e.g. '" + stem + ".*'");
    }
    if (json) {
      report["passed"] = passed;
      report["failed"] = failed;
      report["skipped"] = skipped;
      std::cout << report.dump(2) << "\n";
    } else {
      std::cout << passed << " passed, " << failed << " failed, " << skipped << " skipped\n";
    }
    return failed == 0 ? 0 : 1;
  }
};

}  // namespace

void register_conform_command(CLI::App& app, CommandRegistry& registry) {
  auto command = std::make_shared<ConformCommand>();
  CLI::App* conform_app =
      app.add_subcommand("conform", "run dEQP shader-library .test files (GLES2 shaders) and report failures");
  conform_app->add_option("files", command->files, "dEQP .test files")->required()->check(CLI::ExistingFile);
  conform_app->add_option("--filter", command->filter,
                          "run only cases whose name (group.case or file.group.case) matches this glob");
  conform_app->add_flag("--json", command->json, "print the results as JSON");
  add_quiet_flag(*conform_app, command->quiet);
  conform_app->add_option("--viewport", command->options.viewport_size, "side of the square viewport in pixels")
      ->check(CLI::Range(3, 128))
      ->capture_default_str();
  registry.add(conform_app, [command] { return command->run(); });
}

}  // namespace glint
