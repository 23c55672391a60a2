// render(): one draw per mesh through vertex stage, primitive assembly,
// clipper, setup, rasterizer, fragment stage and output merge.
#include "runtime/pipeline/render.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

#include <sys/mman.h>

#include "runtime/pipeline/clipper.h"
#include "runtime/pipeline/fragment_stage.h"
#include "runtime/pipeline/output_merge.h"
#include "runtime/pipeline/pixel_history.h"
#include "runtime/pipeline/line_setup.h"
#include "runtime/pipeline/point_setup.h"
#include "runtime/pipeline/primitive_assembly.h"
#include "runtime/pipeline/rasterizer.h"
#include "runtime/pipeline/triangle_setup.h"
#include "runtime/threejs/frustum.h"
#include "runtime/threejs/texture.h"
#include "runtime/threejs/uniforms.h"
#include "runtime/pipeline/vertex_stage.h"
#include "runtime/pipeline/worker_pool.h"

namespace glint {

// The framebuffer cut into horizontal stripes of `rows` rows (the last may
// have fewer), top to bottom.
struct Stripes {
  int rows = 1;
  std::vector<PixelRegion> regions;
  size_t of_row(int row) const { return static_cast<size_t>(row / rows); }
};

namespace {

// 32 megapixels: about 700 MB of colour, depth and coverage.
constexpr int64_t kMaxFramebufferPixels = int64_t{1} << 25;

void check_size(const RenderOptions& options) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (options.width < 1 || options.width > kMaxFramebufferSide) {
    bad("image width " + std::to_string(options.width) + " is outside 1.." + std::to_string(kMaxFramebufferSide));
  }
  if (options.height < 1 || options.height > kMaxFramebufferSide) {
    bad("image height " + std::to_string(options.height) + " is outside 1.." + std::to_string(kMaxFramebufferSide));
  }
  const int64_t pixels = int64_t{options.width} * options.height;
  if (pixels > kMaxFramebufferPixels) {
    bad("image of " + std::to_string(options.width) + "x" + std::to_string(options.height) + " has more than " +
        std::to_string(kMaxFramebufferPixels) + " pixels");
  }
}

// Gives `buffer` room for `count` elements, asking the kernel for
// transparent huge pages before any is touched: a one-off frame's buffers
// are touched once, and each 4 KiB page's first touch is a fault that costs
// more than filling it (about 7 µs here, ~11 ms for a 500×500 frame). The
// kernel aligns an anonymous mapping to 2 MiB only when its length is a
// multiple of that, so the capacity is rounded up to where glibc's mapping
// (the buffer and at most 32 bytes of chunk header) ends on a 2 MiB boundary. Only
// a hint: where the kernel or allocator declines, the pages stay small.
template <typename T>
void reserve_untouched(std::vector<T>& buffer, size_t count) {
  constexpr size_t kHugePage = size_t{2} << 20, kChunkHeader = 32, kPage = 4096;
  const size_t bytes = count * sizeof(T);
  buffer.clear();
  buffer.shrink_to_fit();
  if (bytes < kHugePage / 8) {  // a small frame gains nothing
    buffer.reserve(count);
    return;
  }
  const size_t mapped = (bytes + kChunkHeader + kHugePage - 1) / kHugePage * kHugePage;
  buffer.reserve((mapped - kChunkHeader) / sizeof(T));
  const uintptr_t first = reinterpret_cast<uintptr_t>(buffer.data()) & ~uintptr_t{kPage - 1};
  const uintptr_t end = reinterpret_cast<uintptr_t>(buffer.data() + buffer.capacity());
  madvise(reinterpret_cast<void*>(first), end - first, MADV_HUGEPAGE);
}

std::string mesh_label(const Mesh& mesh, size_t index) {
  return "mesh " + std::to_string(index) + (mesh.name.empty() ? std::string() : " '" + mesh.name + "'");
}

void add_statistics(RenderStatistics& total, const RenderStatistics& part) {
  total.vertices_shaded += part.vertices_shaded;
  total.triangles_in += part.triangles_in;
  total.triangles_culled += part.triangles_culled;
  total.triangles_clipped += part.triangles_clipped;
  total.fragments_shaded += part.fragments_shaded;
  total.helper_invocations += part.helper_invocations;
  total.fragments_discarded += part.fragments_discarded;
  total.fragments_depth_failed += part.fragments_depth_failed;
  total.varying_components_interpolated += part.varying_components_interpolated;
  total.fragments_non_finite_colour += part.fragments_non_finite_colour;
}

// A stripe's colour, depth and coverage, at most: what stays in a core's L2
// cache while the stripe is rasterized.
constexpr size_t kStripeBytes = size_t{512} << 10;
constexpr int kMinimumStripeRows = 16;
// Stripes per band: bands take them in turn, and with fewer a scene whose
// pixels gather in one stripe (the shapes sample at 500x500) leaves a band idle.
constexpr size_t kStripesPerBand = 4;

// As few stripes as keep `bands` busy to the end, since every stripe walks
// every setup list's bin and a triangle crossing stripes is rasterized in
// each, but each small enough to stay in the cache. Rows are even, so no
// 2×2 quad straddles two stripes.
Stripes framebuffer_stripes(int width, int height, size_t bands, size_t bytes_per_pixel) {
  const size_t row_bytes = static_cast<size_t>(width) * bytes_per_pixel;
  const int cached_rows = static_cast<int>(std::min<size_t>(kStripeBytes / row_bytes, static_cast<size_t>(height)));
  const size_t stripe_count = kStripesPerBand * bands;
  const int balanced_rows = static_cast<int>((static_cast<size_t>(height) + stripe_count - 1) / stripe_count);
  Stripes stripes;
  stripes.rows = std::max(kMinimumStripeRows, (std::min(cached_rows, balanced_rows) + 1) & ~1);
  for (int first = 0; first < height; first += stripes.rows) {
    stripes.regions.push_back(PixelRegion{0, width - 1, first, std::min(height, first + stripes.rows) - 1});
  }
  return stripes;
}

// Triangles set up per chunk: enough chunks to keep every worker busy to
// the end, few enough that a stripe's walk over every chunk's bin stays short.
constexpr size_t kTrianglesPerChunk = 256;
constexpr size_t kMaxSetupChunks = 64;

// The counters of one band. Bands count fragments concurrently, so each
// has a cache line of its own: counters sharing one would bounce it
// between the cores on every fragment.
struct alignas(64) BandStatistics {
  RenderStatistics counted;
};

// The triangles (SetupTriangle) or points and lines (SetupPrimitive) of
// one chunk, set up in submission order, kept between frames so that their
// plane storage is reused. Aligned, as BandStatistics, since neighbouring
// chunks are set up at once.
template <typename Primitive>
struct alignas(64) SetupList {
  std::vector<Primitive> primitives;
  std::vector<uint32_t> sources;  // the geometry's triangle (or point, or line) number of each
  size_t count = 0;
  // For each stripe, the primitives that reach into it, so that a stripe
  // visits only its own and not every primitive's bounds.
  std::vector<std::vector<uint32_t>> stripe_bins;
  const Stripes* stripes = nullptr;  // the framebuffer's, which the bins follow
  RenderStatistics counted;  // primitives in, clipped and culled

  void clear(const Stripes& framebuffer_stripes) {
    count = 0;
    counted = RenderStatistics{};
    stripes = &framebuffer_stripes;
    stripe_bins.resize(framebuffer_stripes.regions.size());
    for (std::vector<uint32_t>& bin : stripe_bins) bin.clear();
  }
  // The storage for the next primitive, reused from an earlier frame when there is one.
  Primitive& next() {
    if (count == primitives.size()) {
      primitives.emplace_back();
      sources.push_back(0);
    }
    return primitives[count];
  }
  // Keeps the primitive next() gave, binned into the stripes its rows reach.
  void keep(uint32_t source) {
    const Primitive& kept = primitives[count];
    for (size_t stripe = stripes->of_row(kept.first_row); stripe <= stripes->of_row(kept.last_row); ++stripe) {
      stripe_bins[stripe].push_back(static_cast<uint32_t>(count));
    }
    sources[count++] = source;
  }
};
using TriangleList = SetupList<SetupTriangle>;
using PointOrLineList = SetupList<SetupPrimitive>;

// Chunks of `primitive_count` primitives, each set up by whichever worker
// is free into its own list; the lists in chunk order are the submission
// order. `set_up(first, end, worker, list)` sets up one chunk.
template <typename Primitive, typename SetUp>
void set_up_in_chunks(size_t primitive_count, WorkerPool& pool, std::vector<SetupList<Primitive>>& lists,
                      const SetUp& set_up) {
  const size_t chunks = std::clamp<size_t>(primitive_count / kTrianglesPerChunk, 1, kMaxSetupChunks);
  lists.resize(chunks);  // the same every frame for one geometry
  std::atomic<size_t> next_chunk{0};
  auto setup_task = [&](size_t worker) {
    for (size_t chunk = next_chunk++; chunk < chunks; chunk = next_chunk++) {
      set_up(primitive_count * chunk / chunks, primitive_count * (chunk + 1) / chunks, worker, lists[chunk]);
    }
  };
  pool.run(std::min(chunks, pool.size()), setup_task);
}

// The clipper's corner for a shaded vertex.
ClipVertex corner_at(const ShadedVertices& shaded, uint32_t slot) {
  ClipVertex corner;
  corner.position = shaded.positions[slot];
  corner.varyings = shaded.varyings_of(slot);
  return corner;
}

// The shaded corners of one primitive, vertex_id(k) being the geometry's
// vertex of corner k; false when one of them was not shaded.
template <typename VertexId>
bool shaded_corners(const ShadedVertices& shaded, uint32_t count, const VertexId& vertex_id, ClipVertex* corners) {
  for (uint32_t k = 0; k < count; ++k) {
    const uint32_t slot = shaded.slot_of(vertex_id(k));
    if (slot == kNotShaded) return false;
    corners[k] = corner_at(shaded, slot);
  }
  return true;
}

// Sets up one triangle into `list` as `source`; true when its facing culled it.
bool set_up_one(const TriangleSetup& setup, const FaceState& faces, const WindowVertex& a, const WindowVertex& b,
                const WindowVertex& c, uint32_t source, TriangleList& list) {
  const SetupOutcome set_up = setup.setup(a, b, c, faces, list.next());
  if (set_up == SetupOutcome::Drawn) list.keep(source);
  return set_up == SetupOutcome::Culled;
}

// Clips and sets up the geometry's triangles [first, end) into `list`,
// from the window positions and clip codes the vertex stage projected.
void set_up_triangles(const Mesh& mesh, const ShadedVertices& shaded, const VaryingLayout& layout, size_t first,
                      size_t end, int width, int height, const Stripes& stripes, Clipper& clipper,
                      TriangleList& list) {
  list.clear(stripes);
  const Geometry& geometry = *mesh.geometry;
  // three.js r92: frontFaceCW when matrixWorld.determinant() < 0.
  const FaceState faces = face_state(mesh.material->side, glm::determinant(mesh.world) < 0.0f);
  const Viewport viewport{width, height};
  const TriangleSetup setup(width, height, layout.components);
  RenderStatistics counted;
  const bool indexed = !geometry.index.empty();
  for (size_t t = first; t < end; ++t) {
    uint32_t slots[3];
    bool shaded_all = true;
    for (uint32_t k = 0; k < 3; ++k) {
      slots[k] = shaded.slot_of(indexed ? geometry.index[t * 3 + k] : static_cast<uint32_t>(t * 3 + k));
      shaded_all = shaded_all && slots[k] != kNotShaded;
    }
    if (!shaded_all) continue;
    ++counted.triangles_in;
    const uint8_t* codes = shaded.clip_codes.data();
    const uint32_t source = static_cast<uint32_t>(t);

    // A triangle inside the view volume goes to setup as submitted, with
    // the vertex shader's window positions.
    if ((codes[slots[0]] | codes[slots[1]] | codes[slots[2]]) == 0) {
      const std::vector<WindowVertex>& windows = shaded.windows;
      if (set_up_one(setup, faces, windows[slots[0]], windows[slots[1]], windows[slots[2]], source, list)) {
        ++counted.triangles_culled;
      }
      continue;
    }
    if ((codes[slots[0]] & codes[slots[1]] & codes[slots[2]]) != 0) continue;

    ClipVertex corners[3] = {corner_at(shaded, slots[0]), corner_at(shaded, slots[1]), corner_at(shaded, slots[2])};
    ClipVertex polygon[kMaxClipVertices];
    int count = 0;
    const ClipOutcome outcome = clipper.clip_triangle(corners, polygon, count);
    if (outcome == ClipOutcome::Outside) continue;
    ++counted.triangles_clipped;

    WindowVertex window[kMaxClipVertices];
    for (int k = 0; k < count; ++k) {
      window[k] = viewport.to_window(polygon[k].position, !polygon[k].generated);
      window[k].varyings = polygon[k].varyings;
    }
    // Mesa's draw clipper fans the polygon as (v[i-1], v[i], v[0]), which
    // keeps GL's last-vertex provoking convention.
    bool culled = false;
    for (int k = 2; k < count; ++k) {
      culled = set_up_one(setup, faces, window[k - 1], window[k], window[0], source, list) || culled;
    }
    if (culled) ++counted.triangles_culled;
  }
  list.counted = counted;
}

// What set_up_points_or_lines needs of the draw besides the chunk.
struct PointOrLineDraw {
  const ShadedVertices* shaded = nullptr;
  const std::vector<uint32_t>* vertices = nullptr;  // point_and_line_vertices()
  uint32_t per_primitive = 1;                       // 1: points, 2: lines
  uint32_t varying_components = 0;
  bool reads_point_size = false;          // gl_PointSize follows the varyings
  uint32_t point_coord_offset = kNoRegister;
  int width = 0, height = 0;
};

// Clips and sets up the points or lines [first, end) into `list`.
void set_up_points_or_lines(const PointOrLineDraw& draw, size_t first, size_t end, const Stripes& stripes,
                            Clipper& clipper, PointOrLineList& list) {
  list.clear(stripes);
  const ShadedVertices& shaded = *draw.shaded;
  const Viewport viewport{draw.width, draw.height};
  RenderStatistics counted;
  for (size_t primitive_number = first; primitive_number < end; ++primitive_number) {
    ClipVertex ends[2];
    const auto vertex_id = [&](uint32_t k) { return (*draw.vertices)[primitive_number * draw.per_primitive + k]; };
    if (!shaded_corners(shaded, draw.per_primitive, vertex_id, ends)) continue;
    ++counted.triangles_in;

    bool drawn = false;
    if (draw.per_primitive == 1) {
      if (clip_outcode(ends[0].position) != 0) continue;
      WindowVertex window = viewport.to_window(ends[0].position, true);
      window.varyings = ends[0].varyings;
      // A shader that never writes gl_PointSize gets GL's default size 1.
      const float size = draw.reads_point_size ? ends[0].varyings[draw.varying_components] : 1.0f;
      drawn = setup_point(window, size, draw.width, draw.height, draw.varying_components, draw.point_coord_offset,
                          list.next());
    } else {
      ClipVertex clipped[2];
      const ClipOutcome outcome = clipper.clip_line(ends, clipped);
      if (outcome == ClipOutcome::Outside) continue;
      if (outcome == ClipOutcome::Clipped) ++counted.triangles_clipped;
      WindowVertex window[2];
      for (int k = 0; k < 2; ++k) {
        window[k] = viewport.to_window(clipped[k].position, !clipped[k].generated);
        window[k].varyings = clipped[k].varyings;
      }
      drawn = setup_line(window[0], window[1], draw.width, draw.height, draw.varying_components, list.next());
    }
    if (drawn) list.keep(static_cast<uint32_t>(primitive_number));
  }
  list.counted = counted;
}

// three.js clears to the scene background (the lecture's black), alpha 1.
void clear_stripe(Framebuffer& frame, const PixelRegion& stripe, const glm::vec3& background) {
  const size_t first = static_cast<size_t>(stripe.first_row) * static_cast<size_t>(frame.width);
  const size_t end = static_cast<size_t>(stripe.last_row + 1) * static_cast<size_t>(frame.width);
  if (frame.keeps_float_color()) {
    for (size_t p = first; p < end; ++p) {
      frame.color[p * 4 + 0] = background.r;
      frame.color[p * 4 + 1] = background.g;
      frame.color[p * 4 + 2] = background.b;
      frame.color[p * 4 + 3] = 1.0f;
    }
  } else {
    const uint8_t bytes[4] = {unorm8(background.r), unorm8(background.g), unorm8(background.b), unorm8(1.0f)};
    uint32_t pixel;
    std::memcpy(&pixel, bytes, sizeof pixel);
    uint8_t* const color = frame.color8.data();
    for (size_t p = first; p < end; ++p) std::memcpy(color + p * 4, &pixel, sizeof pixel);
  }
  std::fill(frame.depth.begin() + static_cast<ptrdiff_t>(first), frame.depth.begin() + static_cast<ptrdiff_t>(end),
            1.0f);
  std::fill(frame.covered.begin() + static_cast<ptrdiff_t>(first), frame.covered.begin() + static_cast<ptrdiff_t>(end),
            uint8_t{0});
}

const SetupTriangle& planes_of(const SetupTriangle& triangle) { return triangle; }
const SetupTriangle& planes_of(const SetupPrimitive& primitive) { return primitive.attributes; }
uint64_t rasterize(const SetupTriangle& triangle, int height, const PixelRegion& region, QuadSink& sink) {
  return rasterize_triangle(triangle, height, region, sink);
}
uint64_t rasterize(const SetupPrimitive& primitive, int height, const PixelRegion& region, QuadSink& sink) {
  return rasterize_primitive(primitive, height, region, sink);
}

// A stripe's bin names primitives all over the lists, which a big mesh's
// setup has long pushed out of the cache. While bin entry j is rasterized,
// the primitive eight entries on is fetched, and the varying planes of the
// one four on, whose primitive (which says where they are) has arrived.
template <typename Primitive>
void prefetch_ahead(const SetupList<Primitive>& list, const std::vector<uint32_t>& bin, size_t j) {
  constexpr size_t kLine = 64;
  if (j + 8 < bin.size()) {
    const char* primitive = reinterpret_cast<const char*>(&list.primitives[bin[j + 8]]);
    for (size_t at = 0; at < sizeof(Primitive); at += kLine) __builtin_prefetch(primitive + at);
  }
  if (j + 4 < bin.size()) {
    const std::vector<PlaneEquation>& varyings = planes_of(list.primitives[bin[j + 4]]).varyings;
    const char* planes = reinterpret_cast<const char*>(varyings.data());
    for (size_t at = 0; at < varyings.size() * sizeof(PlaneEquation); at += kLine) __builtin_prefetch(planes + at);
  }
}

// Rasterizes every set-up primitive into the stripes a band takes, a stripe
// at a time, so that the stripe's depth and colour stay in cache; the
// frame's first draw clears each stripe just before (`clear`, null
// otherwise), as llvmpipe clears a tile. Bands take the next stripe nobody
// has taken, so they stay busy until the last one. Each pixel is in one
// stripe and sees the triangles in submission order, so the result does not
// depend on which band took which stripe.
template <typename Primitive>
ExecutionError rasterize_band(const std::vector<SetupList<Primitive>>& lists, const std::vector<PixelRegion>& stripes,
                              std::atomic<size_t>& next_stripe, Framebuffer& frame, const glm::vec3* clear,
                              FragmentStage& fragments) {
  const int height = frame.height;
  for (size_t taken = next_stripe++; taken < stripes.size(); taken = next_stripe++) {
    const PixelRegion& stripe = stripes[taken];
    if (clear != nullptr) clear_stripe(frame, stripe, *clear);
    for (const SetupList<Primitive>& list : lists) {
      const std::vector<uint32_t>& bin = list.stripe_bins[taken];
      for (size_t j = 0; j < bin.size(); ++j) {
        if (fragments.error().failed()) break;
        prefetch_ahead(list, bin, j);
        const uint32_t i = bin[j];
        fragments.begin_triangle(planes_of(list.primitives[i]), list.sources[i], /*outlives_batch=*/true);
        rasterize(list.primitives[i], height, stripe, fragments);
      }
    }
  }
  return fragments.flush();
}

// Counts what setup counted, then has each band (one per fragment stage)
// rasterize every list into the stripes it takes. Returns the first band's
// error.
template <typename Primitive>
ExecutionError rasterize_in_bands(WorkerPool& pool, const std::vector<SetupList<Primitive>>& lists,
                                  const std::vector<PixelRegion>& stripes, const glm::vec3* clear,
                                  const std::vector<std::unique_ptr<FragmentStage>>& stages,
                                  std::vector<BandStatistics>& statistics, std::vector<ExecutionError>& errors,
                                  RenderResult& result) {
  for (const SetupList<Primitive>& list : lists) add_statistics(result.statistics, list.counted);
  std::atomic<size_t> next_stripe{0};
  auto band_task = [&](size_t band) {
    errors[band] = rasterize_band(lists, stripes, next_stripe, result.frame, clear, *stages[band]);
  };
  pool.run(stages.size(), band_task);
  for (const BandStatistics& part : statistics) add_statistics(result.statistics, part.counted);
  for (const ExecutionError& band_error : errors) {
    if (band_error.failed()) return band_error;
  }
  return {};
}

}  // namespace

// What one mesh's draw keeps from frame to frame. Its stages refer to its
// layout, merge and statistics, so it lives behind a pointer and never moves.
struct Renderer::MeshDraw {
  const Program* vertex = nullptr;
  const Program* fragment = nullptr;
  uint64_t vertex_serial = 0, fragment_serial = 0;
  uint64_t last_used = 0;  // the draw that used it last, for eviction
  VaryingLayout layout;
  std::vector<std::string> link_warnings;  // repeated every frame, as a one-off render reports them
  std::vector<UniformAssignment> vertex_uniforms, fragment_uniforms;
  std::unique_ptr<VertexStage> vertex_stage;
  ShadedVertices shaded;
  std::unique_ptr<OutputMerge> merge;
  std::vector<Clipper> clippers;             // one per worker
  std::vector<TriangleList> setup_lists;     // one per chunk of triangles
  std::vector<BandStatistics> statistics;    // one per band
  std::vector<std::unique_ptr<FragmentStage>> fragment_stages;
  std::vector<ExecutionError> errors;
  // Points and lines: one list per chunk, and the bands' fragment stages,
  // whose layout adds gl_PointCoord for points.
  std::vector<PointOrLineList> point_or_line_lists;
  VaryingLayout point_or_line_layout;
  bool staged_points = false;  // which of the two the stages below are for
  std::vector<std::unique_ptr<FragmentStage>> point_or_line_stages;
};

Renderer::Renderer(const RenderOptions& options) : options_(options) {
  check_size(options);
  const size_t threads = static_cast<size_t>(std::max(options.threads, 1));
  const size_t bytes_per_pixel = sizeof(float) + sizeof(uint8_t) + (options.float_color ? 4 * sizeof(float) : 4);
  stripes_ = std::make_unique<Stripes>(framebuffer_stripes(options.width, options.height, threads, bytes_per_pixel));
  bands_ = std::clamp<size_t>(threads, 1, stripes_->regions.size());
  pool_ = std::make_unique<WorkerPool>(std::max(options.threads, 1));
  vertex_numberings_ = std::make_unique<VertexNumberings>();
  size_frame();
}

Renderer::~Renderer() = default;

RenderResult Renderer::take_result() {
  RenderResult taken = std::move(result_);
  result_ = RenderResult{};
  return taken;
}

void Renderer::set_observers(RenderObserverFactory observers) { options_.observers = std::move(observers); }

void Renderer::size_frame() {
  Framebuffer& frame = result_.frame;
  const size_t pixels = static_cast<size_t>(options_.width) * static_cast<size_t>(options_.height);
  const bool sized = options_.float_color ? frame.color.size() == pixels * 4 : frame.color8.size() == pixels * 4;
  if (sized && frame.depth.size() == pixels) return;
  frame.width = options_.width;
  frame.height = options_.height;
  // The colour it does not keep is freed, so that rgba8() reads the other.
  reserve_untouched(frame.color, options_.float_color ? pixels * 4 : 0);
  reserve_untouched(frame.color8, options_.float_color ? 0 : pixels * 4);
  reserve_untouched(frame.depth, pixels);
  reserve_untouched(frame.covered, pixels);
  frame.color.resize(options_.float_color ? pixels * 4 : 0);
  frame.color8.resize(options_.float_color ? 0 : pixels * 4);
  frame.depth.resize(pixels);
  frame.covered.resize(pixels);
}

void Renderer::clear_frame() {
  if (!clear_pending_) return;
  auto clear_band = [&](size_t band) {
    for (size_t stripe = band; stripe < stripes_->regions.size(); stripe += bands_) {
      clear_stripe(result_.frame, stripes_->regions[stripe], background_);
    }
  };
  pool_->run(bands_, clear_band);
  clear_pending_ = false;
}

Renderer::MeshDraw& Renderer::mesh_draw(size_t mesh, const MeshPrograms& programs) {
  if (meshes_.size() <= mesh) meshes_.resize(mesh + 1);
  std::vector<std::unique_ptr<MeshDraw>>& draws = meshes_[mesh];
  ++draws_begun_;
  // The programs' serials, not only their addresses: a program compiled
  // where a freed one was must not get the freed one's stages.
  for (std::unique_ptr<MeshDraw>& draw : draws) {
    if (draw->vertex == programs.vertex && draw->fragment == programs.fragment &&
        draw->vertex_serial == programs.vertex->serial.value() &&
        draw->fragment_serial == programs.fragment->serial.value()) {
      draw->last_used = draws_begun_;
      return *draw;
    }
  }
  // A mesh drawn with a few pairs in turn (glint grade draws a student's
  // and the accepted answers') keeps each pair's stages; beyond that, the
  // pair used longest ago gives way.
  constexpr size_t kPairsKept = 8;
  if (draws.size() >= kPairsKept) {
    draws.erase(std::min_element(draws.begin(), draws.end(), [](const auto& a, const auto& b) {
      return a->last_used < b->last_used;
    }));
  }
  draws.push_back(std::make_unique<MeshDraw>());
  std::unique_ptr<MeshDraw>& draw = draws.back();
  draw->last_used = draws_begun_;
  draw->vertex = programs.vertex;
  draw->fragment = programs.fragment;
  draw->vertex_serial = programs.vertex->serial.value();
  draw->fragment_serial = programs.fragment->serial.value();
  draw->layout = link_varyings(*programs.vertex, *programs.fragment, draw->link_warnings);
  draw->vertex_stage = std::make_unique<VertexStage>(*programs.vertex, pool_.get(), vertex_numberings_.get());
  draw->merge = std::make_unique<OutputMerge>(result_.frame, MergeState{});
  draw->clippers.assign(pool_->size(), Clipper(draw->layout.components));
  draw->statistics.resize(bands_);
  draw->errors.resize(bands_);
  for (size_t band = 0; band < bands_; ++band) {
    draw->fragment_stages.push_back(std::make_unique<FragmentStage>(
        *programs.fragment, draw->layout, std::vector<UniformAssignment>{}, options_.execution, *draw->merge,
        draw->statistics[band].counted, options_.width, options_.height));
  }
  return *draw;
}

void Renderer::begin_mesh(MeshDraw& draw, const Mesh& mesh, const Camera& camera, ExecutionOptions& vertex_execution,
                          ExecutionOptions& fragment_execution) {
  const Program& vertex = *draw.vertex;
  const Program& fragment = *draw.fragment;
  const Material& material = *mesh.material;
  std::vector<std::string>& warnings = result_.warnings;
  const MeshTransforms transforms = mesh_transforms(mesh, camera);
  draw.vertex_uniforms = resolve_uniforms(vertex, material, transforms, warnings);
  draw.fragment_uniforms = resolve_uniforms(fragment, material, transforms, warnings);
  set_points_scale(vertex, material, options_.height, draw.vertex_uniforms);
  warnings.insert(warnings.end(), draw.link_warnings.begin(), draw.link_warnings.end());
  if (fragment.builtins.frag_color == kNoRegister && fragment.builtins.frag_data == kNoRegister) {
    warnings.push_back("the fragment shader writes neither gl_FragColor nor gl_FragData; colour is not written");
  }
  // Each stage numbers its own sampler units (runtime/threejs/texture.h).
  vertex_execution = options_.execution;
  fragment_execution = options_.execution;
  vertex_execution.textures = bind_textures(vertex, material, warnings);
  fragment_execution.textures = bind_textures(fragment, material, warnings);
}

ExecutionError Renderer::draw_triangles(const Mesh& mesh, size_t mesh_index, const Camera& camera,
                                        const MeshPrograms& programs) {
  MeshDraw& draw = mesh_draw(mesh_index, programs);
  std::vector<std::string>& warnings = result_.warnings;
  const Material& material = *mesh.material;

  ExecutionOptions vertex_execution, fragment_execution;
  begin_mesh(draw, mesh, camera, vertex_execution, fragment_execution);

  RenderObserver* vertex_observer = options_.observers ? options_.observers(mesh_index, Stage::Vertex, 0) : nullptr;
  draw.vertex_stage->project_to(Viewport{options_.width, options_.height});
  const ExecutionError error = draw.vertex_stage->run(*mesh.geometry, draw.vertex_uniforms, draw.layout,
                                                      vertex_execution, draw.shaded, warnings, vertex_observer,
                                                      mesh_index);
  result_.statistics.vertices_shaded += draw.shaded.positions.size();
  if (error.failed()) return error;

  draw.merge->set_state(merge_state(material));
  for (size_t band = 0; band < bands_; ++band) {
    FragmentStage& stage = *draw.fragment_stages[band];
    stage.begin_draw(draw.fragment_uniforms, fragment_execution);
    stage.set_probe(options_.probe);
    if (options_.observers) stage.set_observer(options_.observers(mesh_index, Stage::Fragment, band), mesh_index);
    draw.statistics[band].counted = RenderStatistics{};
  }
  // All triangles are set up first; then each band rasterizes every list
  // into the stripes it takes.
  const Geometry& geometry = *mesh.geometry;
  const size_t triangle_count = (geometry.index.empty() ? geometry.vertex_count : geometry.index.size()) / 3;
  set_up_in_chunks(triangle_count, *pool_, draw.setup_lists, [&](size_t first, size_t end, size_t worker, TriangleList& list) {
    set_up_triangles(mesh, draw.shaded, draw.layout, first, end, options_.width, options_.height, *stripes_,
                     draw.clippers[worker], list);
  });
  const ExecutionError band_error =
      rasterize_in_bands(*pool_, draw.setup_lists, stripes_->regions, clear_pending_ ? &background_ : nullptr,
                         draw.fragment_stages, draw.statistics, draw.errors, result_);
  clear_pending_ = false;
  return band_error;
}

// Points and lines share the vertex stage, fragment stage and output merge
// of triangles; their primitives are assembled, clipped and set up here.
ExecutionError Renderer::draw_points_or_lines(const Mesh& mesh, size_t mesh_index, const Camera& camera,
                                              const MeshPrograms& programs) {
  MeshDraw& draw = mesh_draw(mesh_index, programs);
  const Program& vertex = *programs.vertex;
  const Program& fragment = *programs.fragment;
  const Geometry& geometry = *mesh.geometry;
  const Material& material = *mesh.material;
  RenderResult& result = result_;
  std::vector<std::string>& warnings = result.warnings;
  const int width = result.frame.width, height = result.frame.height;
  const bool points = mesh.primitive == PrimitiveKind::Points;
  const VaryingLayout& layout = draw.layout;
  ExecutionOptions vertex_execution, fragment_execution;
  begin_mesh(draw, mesh, camera, vertex_execution, fragment_execution);

  // gl_PointSize rides behind the varyings out of the vertex stage, and
  // gl_PointCoord behind them into the fragment stage, as two more planes.
  VaryingLayout vertex_layout = layout;
  const bool reads_point_size = points && vertex.builtins.point_size != kNoRegister;
  if (reads_point_size) {
    VaryingLink size;
    size.name = "gl_PointSize";
    size.vertex_register = vertex.builtins.point_size;
    size.components = 1;
    size.offset = layout.components;
    vertex_layout.links.push_back(size);
    vertex_layout.components += 1;
  }
  VaryingLayout fragment_layout = layout;
  uint32_t point_coord_offset = kNoRegister;
  if (points && fragment.builtins.point_coord != kNoRegister) {
    VaryingLink coord;
    coord.name = "gl_PointCoord";
    coord.fragment_register = fragment.builtins.point_coord;
    coord.components = 2;
    coord.offset = layout.components;
    point_coord_offset = coord.offset;
    fragment_layout.links.push_back(coord);
  }

  // Observers (glint check, the grader's probes) watch points and lines as they watch triangles.
  RenderObserver* vertex_observer = options_.observers ? options_.observers(mesh_index, Stage::Vertex, 0) : nullptr;
  ExecutionError error = draw.vertex_stage->run(geometry, draw.vertex_uniforms, vertex_layout, vertex_execution,
                                                draw.shaded, warnings, vertex_observer, mesh_index);
  result.statistics.vertices_shaded += draw.shaded.positions.size();
  if (error.failed()) return error;

  draw.merge->set_state(merge_state(material));
  if (draw.point_or_line_stages.empty() || draw.staged_points != points) {
    draw.point_or_line_layout = fragment_layout;
    draw.staged_points = points;
    draw.point_or_line_stages.clear();
    for (size_t band = 0; band < bands_; ++band) {
      draw.point_or_line_stages.push_back(std::make_unique<FragmentStage>(
          fragment, draw.point_or_line_layout, std::vector<UniformAssignment>{}, options_.execution, *draw.merge,
          draw.statistics[band].counted, width, height));
    }
  }
  for (size_t band = 0; band < bands_; ++band) {
    FragmentStage& stage = *draw.point_or_line_stages[band];
    stage.begin_draw(draw.fragment_uniforms, fragment_execution);
    stage.set_probe(options_.probe);
    if (options_.observers) stage.set_observer(options_.observers(mesh_index, Stage::Fragment, band), mesh_index);
    draw.statistics[band].counted = RenderStatistics{};
  }

  // Set up in chunks on the workers, then rasterized stripe by stripe by
  // the bands, as triangles are (draw_triangles).
  PointOrLineDraw setup;
  const std::vector<uint32_t> vertices = point_and_line_vertices(geometry, mesh.primitive, setup.per_primitive);
  setup.shaded = &draw.shaded;
  setup.vertices = &vertices;
  setup.varying_components = layout.components;
  setup.reads_point_size = reads_point_size;
  setup.point_coord_offset = point_coord_offset;
  setup.width = width;
  setup.height = height;
  set_up_in_chunks(vertices.size() / setup.per_primitive, *pool_, draw.point_or_line_lists,
                   [&](size_t first, size_t end, size_t worker, PointOrLineList& list) {
                     set_up_points_or_lines(setup, first, end, *stripes_, draw.clippers[worker], list);
                   });
  const ExecutionError band_error =
      rasterize_in_bands(*pool_, draw.point_or_line_lists, stripes_->regions, clear_pending_ ? &background_ : nullptr,
                         draw.point_or_line_stages, draw.statistics, draw.errors, result);
  clear_pending_ = false;
  return band_error;
}

const RenderResult& Renderer::draw(const Scene& scene, const Camera& camera, const std::vector<MeshPrograms>& programs) {
  result_.statistics = RenderStatistics{};
  result_.warnings.clear();
  result_.error = ExecutionError{};
  size_frame();
  background_ = scene.background;
  clear_pending_ = true;

  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const Mesh& mesh = scene.meshes[i];
    if (!mesh.visible) continue;
    const MeshPrograms* mesh_programs = i < programs.size() ? &programs[i] : nullptr;
    if (mesh_programs == nullptr || mesh_programs->vertex == nullptr || mesh_programs->fragment == nullptr) {
      result_.warnings.push_back(mesh_label(mesh, i) + " has no compiled shaders; it is not drawn");
      continue;
    }
    if (!mesh.geometry || !mesh.material) {
      result_.warnings.push_back(mesh_label(mesh, i) + " has no geometry or material; it is not drawn");
      continue;
    }
    // What three.js r92 does not draw, said where it surprises: a geometry without 'position'.
    const bool has_position = mesh.geometry->find("position") != nullptr;
    if (culled_by_frustum(mesh, camera)) {
      if (!has_position) {
        result_.warnings.push_back(mesh_label(mesh, i) + " is not drawn: three.js r92 frustum-culls it, and without "
                                   "a 'position' attribute its bounding sphere is the point at its origin, which the "
                                   "camera does not see (set frustumCulled to false to draw it)");
      }
      continue;
    }
    if (!has_position && mesh.geometry->index.empty()) {
      result_.warnings.push_back(mesh_label(mesh, i) + " has no 'position' attribute and no index: three.js r92 "
                                 "counts the vertices to draw by 'position', so it draws nothing (add an index, "
                                 "or call the attribute 'position')");
    }
    if (options_.probe != nullptr) options_.probe->begin_mesh(i);
    const ExecutionError error = mesh.primitive != PrimitiveKind::Triangles
                                     ? draw_points_or_lines(mesh, i, camera, *mesh_programs)
                                     : draw_triangles(mesh, i, camera, *mesh_programs);
    if (error.failed()) {
      result_.error = error;
      break;
    }
  }
  clear_frame();  // when no draw has cleared it
  return result_;
}

RenderResult render(const Scene& scene, const Camera& camera, const std::vector<MeshPrograms>& programs,
                    const RenderOptions& options) {
  Renderer renderer(options);
  renderer.draw(scene, camera, programs);
  return renderer.take_result();
}

}  // namespace glint
