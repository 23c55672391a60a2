// The arithmetic of glibc's powf and expf on a register of doubles, stated
// once for both vector codes: interp/exponential_lanes.cpp includes this
// twice, inside each code's namespace and target, after defining there
// `Doubles` (the register), fused(a, b, c) (a * b + c, rounded once),
// product(a, b) and splat(value). Each step is one of the FMA build's, in
// its order, so that every rounding is the same.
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
