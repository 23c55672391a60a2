// The arithmetic of glibc's powf and expf on a register of doubles, stated
// once for both vector codes: interp/exponential_lanes.cpp includes this
// twice, inside each code's namespace and target, after defining there
// `Doubles` (the register), fused(a, b, c) (a * b + c, rounded once),
// fused_subtract(a, b, c) (a * b - c), product, sum, difference and
// splat(value). Each step is one of the FMA build's, in its order, so that
// every rounding is the same.
// (No include guard: each inclusion defines the steps for one code.)

// log2(x) = whole + log2(1 + r), whole being the exponent plus its
// subinterval's log2(c): the degree-5 polynomial as powf evaluates it.
inline Doubles log2_of_reduced(Doubles r, Doubles whole) {
  const Doubles high = fused(r, splat(kLog2Polynomial[0]), splat(kLog2Polynomial[1]));
  const Doubles middle = fused(r, splat(kLog2Polynomial[2]), splat(kLog2Polynomial[3]));
  const Doubles r2 = product(r, r);
  Doubles log2_x = fused(r, splat(kLog2Polynomial[4]), whole);
  const Doubles r4 = product(r2, r2);
  log2_x = fused(r2, middle, log2_x);
  return fused(high, r4, log2_x);
}

// scale * 2^r ~ scale * (1 + E2 r + E1 r^2 + E0 r^3), with powf's
// coefficients or expf's (kExp2Polynomial, kExpPolynomial).
inline Doubles scaled_exp2_polynomial(Doubles r, Doubles scale, const double (&coefficients)[3]) {
  Doubles high = fused(r, splat(coefficients[0]), splat(coefficients[1]));
  const Doubles r2 = product(r, r);
  const Doubles low = fused(r, splat(coefficients[2]), splat(1.0));
  high = fused(high, r2, low);
  return product(high, scale);
}

// y log2(x) for x = 2^k z, z in the subinterval whose reciprocal and log2
// of centre are given.
inline Doubles exponent_of_power(Doubles z, Doubles reciprocal, Doubles k, Doubles log2_of_centre, Doubles y) {
  const Doubles r = fused(z, reciprocal, splat(-1.0));
  return product(y, log2_of_reduced(r, sum(k, log2_of_centre)));
}

// t = j/32 + r: `shifted` holds j in its low bits, for the table and the
// exponent.
struct Exp2Reduction {
  Doubles r, shifted;
};

// powf's reduction of y log2(x).
inline Exp2Reduction reduce_for_exp2(Doubles t) {
  const Doubles shifted = sum(t, splat(kExp2Shift));
  return {difference(t, difference(shifted, splat(kExp2Shift))), shifted};
}

// expf's reduction of x: 32 x / ln 2 = j + r', with r' = 32 r.
inline Exp2Reduction reduce_for_exp(Doubles x) {
  const Doubles factor = splat(kThirtyTwoOverLn2);
  const Doubles shifted = fused(factor, x, splat(kExpShift));
  return {fused_subtract(factor, x, difference(shifted, splat(kExpShift))), shifted};
}

// Each group of eight lanes some of which are wanted, through `step`,
// which returns the lanes of its eight that it leaves to libm; the others
// are skipped (a Phong highlight's pow(max(dot(R, V), 0.0), n) wants none
// where its surface faces away).
template <class Step>
inline uint64_t each_wanted_eight(uint64_t wanted, const Step& step) {
  uint64_t outside = 0;
  for (int lane = 0; lane < kBatchLanes; lane += 8) {
    if ((wanted >> lane & 0xff) == 0) continue;
    outside |= static_cast<uint64_t>(step(lane)) << lane;
  }
  return outside;
}
