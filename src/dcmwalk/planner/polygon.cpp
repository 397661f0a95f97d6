#include "dcmwalk/planner/polygon.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "dcmwalk/common/error.hpp"

namespace dcmwalk::planner {

HalfPlanes HalfPlanes::fromVertices(const Eigen::Vector2d* v, int count, const std::string& field) {
  if (count < 3) throw ConfigError(expectedGot(field, "a convex polygon of at least 3 vertices", count));
  if (count > kMax) throw ConfigError(expectedGot(field, "at most " + std::to_string(kMax) + " vertices", count));
  for (int i = 0; i < count; ++i)
    if (!v[i].allFinite()) throw ConfigError(field + ": expected finite vertices, got a NaN or an infinity");
  // Orientation from the signed area; every turn must have the same sign (convex, no collinear triple).
  double area2 = 0;
  for (int i = 0; i < count; ++i) {
    const auto& p = v[i];
    const auto& q = v[(i + 1) % count];
    area2 += p.x() * q.y() - p.y() * q.x();
  }
  double scale = 0;
  for (int i = 0; i < count; ++i) scale = std::max(scale, (v[i] - v[0]).norm());
  if (!(std::abs(area2) > 1e-12 * std::max(scale * scale, 1e-30)) || scale <= 0)
    throw ConfigError(expectedGot(field, "a polygon of non-zero area", "a degenerate one"));
  const double sgn = area2 > 0 ? 1.0 : -1.0;
  HalfPlanes H;
  H.n = count;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d p = v[i], q = v[(i + 1) % count], s = v[(i + 2) % count];
    const Eigen::Vector2d e1 = q - p, e2 = s - q;
    if (e1.norm() <= 1e-12 * scale) throw ConfigError(expectedGot(field, "distinct vertices", "a repeated one"));
    const double turn = sgn * (e1.x() * e2.y() - e1.y() * e2.x());
    if (!(turn > 1e-12 * scale * scale))
      throw ConfigError(expectedGot(field, "a convex polygon", "a non-convex one (vertex " + std::to_string((i + 1) % count) + ")"));
    // Outward normal of edge p -> q for a counter-clockwise polygon is (e.y, -e.x).
    Eigen::Vector2d nrm(sgn * e1.y(), -sgn * e1.x());
    nrm.normalize();
    H.A.row(i) = nrm.transpose();
    H.b[i] = nrm.dot(p);
  }
  // A simple polygon with all turns of one sign can still wind twice (a star): total turning must be 2 pi.
  double turning = 0;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d e1 = v[(i + 1) % count] - v[i], e2 = v[(i + 2) % count] - v[(i + 1) % count];
    turning += std::atan2(e1.x() * e2.y() - e1.y() * e2.x(), e1.dot(e2));
  }
  if (std::abs(std::abs(turning) - 2 * M_PI) > 1e-6)
    throw ConfigError(expectedGot(field, "a convex polygon", "a self-intersecting one"));
  return H;
}

HalfPlanes HalfPlanes::box(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  HalfPlanes H;
  H.n = 4;
  H.A.row(0) << 1, 0;
  H.b[0] = hi.x();
  H.A.row(1) << 0, 1;
  H.b[1] = hi.y();
  H.A.row(2) << -1, 0;
  H.b[2] = -lo.x();
  H.A.row(3) << 0, -1;
  H.b[3] = -lo.y();
  return H;
}

double HalfPlanes::violation(const Eigen::Vector2d& r) const {
  double v = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) v = std::max(v, A.row(i).dot(r) - b[i]);
  return v;
}

void HalfPlanes::validate(const std::string& field) const {
  if (n < 1 || n > kMax) throw ConfigError(expectedGot(field, "1 to 8 halfplanes", n));
  if (!A.topRows(n).allFinite() || !b.head(n).allFinite())
    throw ConfigError(field + ": expected finite halfplanes, got a NaN or an infinity");
  Eigen::Vector2d r;
  if (!minimizeOverPolygon(Eigen::Vector2d::Ones(), Eigen::Vector2d::Zero(), *this, r))
    throw ConfigError(expectedGot(field, "a non-empty polygon", "an empty one"));
}

bool minimizeOverPolygon(const Eigen::Vector2d& h, const Eigen::Vector2d& c, const HalfPlanes& P,
                         Eigen::Vector2d& r) {
  r = c;
  double scale = 1.0;
  for (int i = 0; i < P.n; ++i) scale = std::max(scale, std::abs(P.b[i]));
  const double tol = 1e-12 * scale + 1e-13;
  if (P.violation(c) <= tol) return true;
  const Eigen::Vector2d hinv = h.cwiseInverse();
  double best = std::numeric_limits<double>::infinity();
  bool found = false;
  auto consider = [&](const Eigen::Vector2d& x) {
    if (P.violation(x) > tol) return;
    const Eigen::Vector2d d = x - c;
    const double cost = h.x() * d.x() * d.x() + h.y() * d.y() * d.y();
    if (cost < best) best = cost, r = x, found = true;
  };
  for (int i = 0; i < P.n; ++i) {  // one active edge: r = c - lambda H^-1 a
    const Eigen::Vector2d a = P.A.row(i).transpose();
    const double den = a.dot(hinv.cwiseProduct(a));
    if (den <= 0) continue;
    const double lam = (a.dot(c) - P.b[i]) / den;
    if (lam < 0) continue;
    consider(c - lam * hinv.cwiseProduct(a));
  }
  for (int i = 0; i < P.n; ++i)  // two active edges: their intersection
    for (int j = i + 1; j < P.n; ++j) {
      Eigen::Matrix2d M;
      M.row(0) = P.A.row(i);
      M.row(1) = P.A.row(j);
      const double det = M.determinant();
      if (std::abs(det) < 1e-12) continue;
      consider(M.inverse() * Eigen::Vector2d(P.b[i], P.b[j]));
    }
  return found;
}

}  // namespace dcmwalk::planner
