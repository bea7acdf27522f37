#include "bsgen/solve/lynch_gray.hpp"

#include <cmath>

namespace bsgen {

std::complex<double> LynchGray::elevation(double r) const {
  using C = std::complex<double>;
  const C i(0.0, 1.0);
  const C k = i * omega * (i * omega + tau) / g;
  const double alpha = h0 / (r1 * r1);
  const C root = std::sqrt(1.0 + k / alpha);
  const C sp = -1.0 + root, sm = -1.0 - root;
  // Scaled powers (r/r2)^s keep the 2×2 system well conditioned.
  const auto pw = [&](double x, C s) { return std::exp(s * std::log(x / r2)); };
  // A' sp (r1/r2)^{sp} + B' sm (r1/r2)^{sm} = 0 (η̂' (r1) = 0 after multiplying by r1), A' + B' = a.
  const C ap = sp * pw(r1, sp), bm = sm * pw(r1, sm);
  const C A = amplitude * bm / (bm - ap);
  const C B = amplitude - A;
  return A * pw(r, sp) + B * pw(r, sm);
}

} // namespace bsgen
