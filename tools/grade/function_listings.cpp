#include "tools/grade/function_listings.h"

#include <mutex>
#include <string>
#include <utility>

#include "interp/kept_list.h"

namespace glint::grade {

namespace {

// A material option added would change the listing without changing the
// key below; this fails first, so that it is added to the key too.
static_assert(sizeof(MaterialOptions) == 2 * sizeof(bool), "a new material option must join ListingKey::operator==");

struct ListingKey {
  ShaderSource source;
  Stage stage = Stage::Vertex;
  MaterialOptions options;

  bool operator==(const ListingKey& other) const {
    return stage == other.stage && options.raw == other.options.raw &&
           options.vertex_colors == other.options.vertex_colors && source == other.source;
  }
};

// More than one submission's shaders, few enough that looking through them costs nothing.
constexpr size_t kKeptListings = 32;

}  // namespace

FunctionListing listed_functions(const ShaderSource& source, Stage stage, const MaterialOptions& options) {
  static std::mutex mutex;
  static KeptList<ListingKey, FunctionListing> kept(kKeptListings);
  const ListingKey key{source, stage, options};
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (const FunctionListing* listing = kept.find(key)) return *listing;
  }
  FunctionListing listing = list_functions(source, stage, options);
  std::lock_guard<std::mutex> lock(mutex);
  kept.keep(key, listing);
  return listing;
}

}  // namespace glint::grade
