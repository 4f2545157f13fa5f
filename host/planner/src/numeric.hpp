// Private numeric helpers shared by the planner's sources: 10-point Gauss–Legendre quadrature
// (arc lengths of the ellipse and of the trajectories) and the number format of error messages.
#pragma once

#include <array>
#include <cstddef>
#include <sstream>
#include <string>

namespace pushgrasp::planner::detail {

/// ∫_a^b f by 10-point Gauss–Legendre: exact for polynomials of degree 19, so on short,
/// analytic pieces (an ellipse's or a curve's speed) exact to rounding.
template <class F>
double gaussLegendre(const F& f, double a, double b) {
  static constexpr std::array<double, 5> kNodes{0.1488743389816312, 0.4333953941292472, 0.6794095682990244,
                                                0.8650633666889845, 0.9739065285171717};
  static constexpr std::array<double, 5> kWeights{0.2955242247147529, 0.2692667193099963, 0.2190863625159820,
                                                  0.1494513491505806, 0.0666713443086881};
  const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
  double acc = 0.0;
  for (std::size_t i = 0; i < kNodes.size(); ++i) {
    acc += kWeights[i] * (f(mid - half * kNodes[i]) + f(mid + half * kNodes[i]));
  }
  return acc * half;
}

/// A value as error messages show it (default stream format).
inline std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace pushgrasp::planner::detail
