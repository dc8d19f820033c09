#include "controller/nmpc/measured_state.h"

#include "controller/nmpc/layout.h"

namespace cablesim::nmpc {

using namespace layout;

MeasuredState::MeasuredState(int n) : cables(n) {}

void MeasuredState::pack(Eigen::Ref<Eigen::VectorXd> x) const {
  x.segment<3>(kP) = p;
  x.segment<3>(kV) = v;
  x.segment<4>(kQ) = q;
  x.segment<3>(kW) = omega;
  for (int i = 0; i < num_cables(); ++i) {
    x.segment<3>(s(i)) = cables[i].s;
    x.segment<3>(r(i)) = cables[i].r;
    x.segment<3>(rdot(i)) = cables[i].rdot;
  }
}

void MeasuredState::unpack(const Eigen::Ref<const Eigen::VectorXd>& x) {
  p = x.segment<3>(kP);
  v = x.segment<3>(kV);
  q = x.segment<4>(kQ);
  omega = x.segment<3>(kW);
  for (int i = 0; i < num_cables(); ++i) {
    cables[i].s = x.segment<3>(s(i));
    cables[i].r = x.segment<3>(r(i));
    cables[i].rdot = x.segment<3>(rdot(i));
  }
}

}  // namespace cablesim::nmpc
