#include "dcmwalk/wholebody/ik_fallback.hpp"

namespace dcmwalk::wholebody {

void LeastSquaresFallback::initialize(int nv) {
  K_ = Eigen::MatrixXd::Identity(nv, nv);
  rhs_ = Eigen::VectorXd::Zero(nv);
  x_ = Eigen::VectorXd::Zero(nv);
  llt_ = std::make_unique<Eigen::LLT<Eigen::MatrixXd>>(nv);
  llt_->compute(K_);
}

bool LeastSquaresFallback::solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A,
                                 const Eigen::VectorXd& b, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                 double w) {
  if (!llt_ || H.rows() != K_.rows()) return false;
  K_ = H;
  K_.noalias() += w * A.transpose() * A;
  rhs_ = -g;
  rhs_.noalias() += w * A.transpose() * b;
  llt_->compute(K_);
  if (llt_->info() != Eigen::Success) return false;
  x_ = rhs_;
  llt_->solveInPlace(x_);
  const int n = static_cast<int>(lo.size());
  x_.tail(n) = x_.tail(n).cwiseMax(lo).cwiseMin(hi);
  return x_.allFinite();
}

}  // namespace dcmwalk::wholebody
