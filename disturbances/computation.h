// skipped NMPC updates (disturbances.computation): every scheduled update is
// skipped with a fixed probability, drawn from its own random stream; a
// skipped update leaves the previous plan running.
#pragma once

#include "disturbances/random.h"

namespace cablesim::disturbances {

class UpdateSkips {
 public:
  UpdateSkips(double probability, unsigned seed);
  // is this scheduled update skipped? (one draw per call when on). never allocates.
  bool skip();
  long skipped() const { return skipped_; }

 private:
  double p_;
  long skipped_ = 0;
  Random rng_;
};

}  // namespace cablesim::disturbances
