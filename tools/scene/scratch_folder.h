// A folder of glint's own under /tmp, removed with everything in it when
// the object goes: for files a tool writes only to read back or to time.
#pragma once

#include <string>

namespace glint {

class ScratchFolder {
 public:
  // `prefix` names the tool ("glint-view"). Throws std::runtime_error when
  // /tmp has no room for it.
  explicit ScratchFolder(const std::string& prefix);
  ~ScratchFolder();
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace glint
