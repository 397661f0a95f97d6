// Convex support polygons as halfplanes (the H-representation of planner::SupportPolygon, the one polygon type of
// the planner and of the DCM controllers), and the exact small QP over one of them used by the DCM controllers.
//
// HalfPlanes: A r <= b, rows [0, n) used, at most kMax = 8 rows, A (8 x 2) unit outward normals, b (8) [m].
// Ground-plane 2-D points r [m] in the world frame W. Fixed size: no heap allocation anywhere here.
#pragma once

#include <Eigen/Core>
#include <string>

namespace dcmwalk::planner {

struct HalfPlanes {
  static constexpr int kMax = 8;
  Eigen::Matrix<double, kMax, 2> A = Eigen::Matrix<double, kMax, 2>::Zero();
  Eigen::Matrix<double, kMax, 1> b = Eigen::Matrix<double, kMax, 1>::Zero();
  int n = 0;

  /// From the vertices (n x 2 or 2 x n given as pointer + count) of a polygon, either orientation.
  /// Throws ConfigError naming `field` when it has fewer than 3 vertices, more than kMax, zero area,
  /// repeated vertices, or is not convex.
  static HalfPlanes fromVertices(const Eigen::Vector2d* v, int count, const std::string& field);
  /// Axis-aligned rectangle [lo, hi] (a convenience for tests and benches).
  static HalfPlanes box(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);
  /// max_i (a_i' r - b_i): <= 0 inside [m].
  double violation(const Eigen::Vector2d& r) const;
  bool contains(const Eigen::Vector2d& r, double tol = 1e-9) const { return violation(r) <= tol; }
  /// Throws ConfigError naming `field` unless 1 <= n <= kMax, finite, and the set is non-empty (some point
  /// satisfies all rows) -- the check used on polygons given at run time by a caller.
  void validate(const std::string& field) const;
};

/// Exact solution of   min_r  sum_i h_i (r_i - c_i)^2   s.t.  A r <= b   (h (2) > 0),
/// by enumeration of the candidate active sets (none, one edge, two edges): the minimizer of a strictly
/// convex quadratic over a polygon is one of them, so the feasible candidate of least cost is the optimum.
/// Returns false (r = c) when no candidate is feasible (an empty polygon).
bool minimizeOverPolygon(const Eigen::Vector2d& h, const Eigen::Vector2d& c, const HalfPlanes& P,
                         Eigen::Vector2d& r);

}  // namespace dcmwalk::planner
