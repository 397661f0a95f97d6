// First-order discrete low-pass y += alpha (u - y), the coefficient of a cutoff fc [Hz] at a period dt [s]:
//   alpha = 1 - exp(-2 pi fc dt)   (in (0, 1) for fc, dt > 0; the exact discretization of 1 / (1 + s / (2 pi fc)))
// The one formula of the estimator's, the ZMP-CoM controller's, the foot CoP's and the tilt correction's filters;
// each caller decides what a cutoff of 0 means (pass-through or off).
#pragma once

#include <cmath>

namespace dcmwalk {

inline double lowPassAlpha(double cutoff_hz, double dt) { return 1.0 - std::exp(-2.0 * M_PI * cutoff_hz * dt); }

}  // namespace dcmwalk
