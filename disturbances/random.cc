#include "disturbances/random.h"

#include <cmath>

namespace cablesim::disturbances {

Random::Random(unsigned seed, std::uint32_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), stream};
  gen_.seed(seq);
}

double Random::uniform() { return static_cast<double>(gen_() >> 11) * 0x1p-53; }

double Random::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Box-Muller: two independent deviates from two uniforms, u1 in (0, 1]
  const double u1 = 1.0 - uniform(), u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1)), a = 2.0 * 3.14159265358979323846 * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

}  // namespace cablesim::disturbances
