// The FPU modes a run computes in. llvmpipe runs shaders with SSE's
// denormals-are-zero and flush-to-zero bits set (measured in
// tests/float_semantics_test.cpp): arithmetic and comparisons read a
// denormal operand as zero and give zero instead of a denormal result,
// while moves, negation and abs keep the bits. The executor sets the same
// bits for its float models (Fp32, MediumpAsFp16), which costs nothing per
// op, and clears them for the Fp64 reference, which keeps IEEE denormals.
// Observers run inside the run, so in its modes too (for the checks' fp64
// shadow that only touches doubles below 2^-1022).
#pragma once

#include <cstdint>

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define GLINT_HAS_SSE_CONTROL 1
#else
#define GLINT_HAS_SSE_CONTROL 0
#endif

namespace glint {

// Holds the calling thread in the denormal modes a float model needs
// (flushed for the float models, IEEE for Fp64) while it lives, and gives
// the previous modes back after. Writing MXCSR costs about 200 ns on the
// AMD EPYC measured here, as much as a run of a small shader, so it writes
// only when the modes differ: a caller that runs many batches can hold one
// around all of them, and each run inside then writes nothing. Without SSE
// the FPU is left alone and denormals follow IEEE.
class FloatModes {
 public:
  explicit FloatModes(bool flush_denormals) {
#if GLINT_HAS_SSE_CONTROL
    previous_ = _mm_getcsr();
    const uint32_t wanted = flush_denormals ? previous_ | kDenormalBits : previous_ & ~kDenormalBits;
    changed_ = wanted != previous_;
    if (changed_) _mm_setcsr(wanted);
#else
    (void)flush_denormals;
#endif
  }
  ~FloatModes() {
#if GLINT_HAS_SSE_CONTROL
    if (changed_) _mm_setcsr(previous_);
#endif
  }
  FloatModes(const FloatModes&) = delete;
  FloatModes& operator=(const FloatModes&) = delete;

 private:
#if GLINT_HAS_SSE_CONTROL
  // Flush-to-zero (MXCSR bit 15) and denormals-are-zero (bit 6).
  static constexpr uint32_t kDenormalBits = 0x8040;
  uint32_t previous_ = 0;
  bool changed_ = false;
#endif
};

}  // namespace glint
