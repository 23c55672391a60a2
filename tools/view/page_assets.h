// The page's own files (tools/view/page/), built into glint so that the page
// works offline and nothing is read from disk or fetched from elsewhere.
// The definition is generated at build time by tools/view/embed_page.cmake.
#pragma once

#include <cstddef>
#include <string>

namespace glint::view {

struct PageAsset {
  const char* name;  // the file's name in tools/view/page/, e.g. "view.js"
  const unsigned char* bytes;
  size_t size;
};

// The asset named exactly `name`, or null.
const PageAsset* find_page_asset(const std::string& name);

}  // namespace glint::view
