// Norm of a plane-rotation pair, shared by the Givens code of the HCOD.
#pragma once

#include <cmath>

namespace hqp::detail {

/// sqrt(a^2 + b^2); std::hypot (slow) only where the squares would underflow.
inline double planeNorm(double a, double b) {
  const double rho = std::sqrt(a * a + b * b);
  return rho > 1e-150 ? rho : std::hypot(a, b);
}

/// The plane rotation [c s; -s c] that takes (a, b) to (rho, 0): c = a / rho, s = b / rho.
struct PlaneRotation {
  double c, s, rho;
};
inline PlaneRotation planeRotation(double a, double b) {
  const double rho = planeNorm(a, b);
  return {a / rho, b / rho, rho};
}

}  // namespace hqp::detail
