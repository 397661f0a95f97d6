// WholeBodyIk::moveWorld: the position-mode IK's integrated state moved by a rigid motion (qp_ik.hpp).
#include "dcmwalk/wholebody/qp_ik.hpp"

namespace dcmwalk::wholebody {

void WholeBodyIk::moveWorld(const model::Pose& T) {
  if (velocity_mode_ || !have_state_) return;
  auto move = [&](model::Pose& P) {
    P.p = T.R * P.p + T.p;
    P.R = T.R * P.R;
  };
  move(W_H_B_eval_);
  move(out_.W_H_B_des);
  for (auto* v : {&int_L_, &int_R_, &int_C_, &int_k_}) *v = T.R * *v;  // k_hip_ is in the heading frame
  prev_nu_.head<3>() = T.R * prev_nu_.head<3>().eval();
  prev_nu_.segment<3>(3) = T.R * prev_nu_.segment<3>(3).eval();
  if (out_.nu.size() == prev_nu_.size()) out_.nu.head<6>() = prev_nu_.head<6>();
}

}  // namespace dcmwalk::wholebody
