// Discrete loop stability, the one implementation of the ZMP-CoM loop's (simplified/zmp_com.hpp) and the velocity
// IK's task loops' (wholebody/qp_ik.hpp) margins: the spectral radius of a monic characteristic polynomial (the
// largest root modulus, from its companion matrix) and a gain margin found by bisection.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace dcmwalk {

/// Largest root modulus of z^N + c[1] z^(N-1) + ... + c[N]; c (N + 1) with c[0] = 1 (not read), N >= 1.
inline double monicSpectralRadius(const Eigen::VectorXd& c) {
  const int N = static_cast<int>(c.size()) - 1;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(N, N);  // companion matrix
  for (int j = 0; j < N; ++j) C(0, j) = -c[j + 1];
  for (int i = 1; i < N; ++i) C(i, i - 1) = 1.0;
  return Eigen::EigenSolver<Eigen::MatrixXd>(C, false).eigenvalues().cwiseAbs().maxCoeff();
}

/// The largest factor m in [1e-9, 100] for which stable(m) holds, by bisection to 1e-6 relative (stable is assumed
/// monotone: true below the margin, false above); 0 if not even 1e-9 is stable, 100 if 100 is.
template <class Stable>
double gainMarginByBisection(Stable stable) {
  if (!stable(1e-9)) return 0.0;
  if (stable(100.0)) return 100.0;
  double lo = 1e-9, hi = 100.0;
  while (hi - lo > 1e-6 * hi) {
    const double m = 0.5 * (lo + hi);
    (stable(m) ? lo : hi) = m;
  }
  return lo;
}

}  // namespace dcmwalk
