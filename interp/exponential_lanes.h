// GLSL ES 1.00 §8.2 pow and exp over a batch of float lanes, eight at a
// time with AVX2 and FMA, giving the bits that this machine's libm powf and
// expf give. glint's float models take libm's value for both (see
// pow_special_cases in interp/float_kernels.h); calling it lane by lane was
// a fifth of a Cook-Torrance frame.
#pragma once

#include <cstdint>

#include "interp/executor.h"

namespace glint::exponential {

// The two vector codes: AVX2 and FMA, or AVX-512 (F, DQ and VL), which
// holds eight lanes' doubles in one register.
enum class VectorCode { Avx2, Avx512 };

// Whether this CPU has what `code` needs.
bool cpu_runs(VectorCode code);

// Whether the batch functions below run vector code: the executor runs its
// AVX2 kernels (interp/executor_run.cpp), and the vector code gave libm's
// bits on every probe of a check made once per process (AVX-512's where the
// CPU has it, else AVX2's). Otherwise they call libm for every wanted lane.
bool vector_code_runs();
// "avx512", "avx2" or "none (libm)", for glint --version.
const char* vector_code_name();

// result[lane] = powf(x[lane], y[lane]) for each lane whose bit is set in
// `wanted`; the other lanes of result get unspecified values. Lanes outside
// the vector code's range (x not a positive normal float, y zero or not
// finite, y * log2(x) >= 126 or in (-150, -149)) call powf.
void pow_batch(const Scalar* x, const Scalar* y, Scalar* result, uint64_t wanted);

// result[lane] = expf(x[lane]) for the wanted lanes; lanes with |x| >= 88
// (where expf may overflow or underflow) or NaN call expf.
void exp_batch(const Scalar* x, Scalar* result, uint64_t wanted);

// One vector code alone, for the tests: it writes the lanes it computes
// and returns the mask of those it leaves to libm. Call only when
// cpu_runs(code).
uint64_t pow_batch_vector_only(VectorCode code, const Scalar* x, const Scalar* y, Scalar* result);
uint64_t exp_batch_vector_only(VectorCode code, const Scalar* x, Scalar* result);

}  // namespace glint::exponential
