// What the glint grade tests share: the assignment and fixtures they grade,
// a fresh folder of their own below the build folder, whole files as text
// or JSON.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

namespace glint::testing_support {

// The w06 assignment, and the submissions tests/data/grade holds for it.
inline const std::string kAssignment = std::string(GLINT_SOURCE_DIR) + "/samples/assignments/w06/assignment.toml";
inline const std::string kFixtures = std::string(GLINT_SOURCE_DIR) + "/tests/data/grade";

// An empty folder `name` below the build folder's `group`.
inline std::string fresh_test_folder(const std::string& group, const std::string& name) {
  const std::filesystem::path folder = std::filesystem::path(GLINT_BINARY_DIR) / group / name;
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder.string();
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

inline nlohmann::json read_json(const std::filesystem::path& path) { return nlohmann::json::parse(read_text(path)); }

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace glint::testing_support
