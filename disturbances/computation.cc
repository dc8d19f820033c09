#include "disturbances/computation.h"

namespace cablesim::disturbances {

UpdateSkips::UpdateSkips(double probability, unsigned seed) : p_(probability), rng_(seed, stream::nmpc_skips) {}

bool UpdateSkips::skip() {
  if (p_ <= 0) return false;
  const bool s = rng_.uniform() < p_;
  skipped_ += s;
  return s;
}

}  // namespace cablesim::disturbances
