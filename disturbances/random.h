// reproducible random numbers for the disturbances: std::mt19937_64 seeded from
// the scenario's seed and a stream number, one stream per effect, so that
// turning one effect on or off never changes the numbers of another. normal
// deviates come from the generator's raw bits by Box-Muller (the output of
// std::normal_distribution is not fixed by the standard; this is).
#pragma once

#include <cstdint>
#include <random>

namespace cablesim::disturbances {

// stream numbers (part of the reproducibility of every run: do not renumber)
namespace stream {
inline constexpr std::uint32_t turbulence = 1;
inline constexpr std::uint32_t nmpc_skips = 2;
// + scenario::MeasuredState index
inline constexpr std::uint32_t sensing = 16;
}  // namespace stream

class Random {
 public:
  Random(unsigned seed, std::uint32_t stream);
  // uniform in [0, 1), 53 random bits
  double uniform();
  // standard normal
  double normal();

 private:
  std::mt19937_64 gen_;
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace cablesim::disturbances
