#pragma once
// Angles in radians.

namespace prismcad {

/// `a` turned by whole turns into (-pi, pi].
inline double wrapped_angle(double a) {
  constexpr double kPi = 3.14159265358979323846;
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

}  // namespace prismcad
