// timing of the NMPC real-time iteration for 2..10 UAVs (N = 20, h = 2 s),
// single-threaded: one full RTI step (shift + prepare + feedback) and the
// feedback alone (measurement to command), median and p99 over a closed loop
// on the nominal model that flies the load from rest to the paper's set point
// (UAVs on a ring, see test::ring_params).
//
//   bench_nmpc [steps per size (default 200)] [sizes ...]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "controller/nmpc/model.h"
#include "controller/nmpc/nmpc.h"
#include "tests/controller/nmpc/nmpc_test_utils.h"

using namespace cablesim;
using namespace cablesim::nmpc;

namespace {

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - 1);
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 200;
  std::vector<int> sizes;
  for (int a = 2; a < argc; ++a) sizes.push_back(std::atoi(argv[a]));
  if (sizes.empty()) sizes = {2, 4, 6, 8, 10};

  std::printf("%4s %5s | %9s %9s | %9s %9s | %9s %9s | %6s %8s %s\n", "uavs", "nx", "step med",
              "step p99", "fb med", "fb p99", "prep med", "qp med", "qp it", "failures",
              "(ms; qp it = median interior-point iterations)");
  for (const int n : sizes) {
    const NmpcParams p = test::ring_params(n);  // the test problem, also used by the tests
    Nmpc nmpc(p);
    Reference ref(p);
    ref.set_constant(Vec3(10, 3, 5), Vec4(0.6533, 0.2706, -0.2706, 0.6533).normalized(),
                     p.model.load_mass * 9.81 / n);
    // plant: the nominal model driven by the first input of every solution
    const LoadCableModel model(p.model);
    Rk4 plant(model, 4);
    Eigen::VectorXd x = test::rest_state(n), xn(layout::nx(n));

    std::vector<double> step_ms, fb_ms, prep_ms, qp_ms, qp_it;
    int failures = 0;
    nmpc.prepare(ref);
    nmpc.feedback(x);  // initialisation step, not timed
    for (int k = 0; k < steps; ++k) {
      plant.integrate(x, nmpc.input(0), nmpc.dt(), xn);
      x = xn;
      const auto t0 = std::chrono::steady_clock::now();
      nmpc.shift();
      nmpc.prepare(ref);
      const SolveStats st = nmpc.feedback(x);
      const double total =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      step_ms.push_back(total);
      fb_ms.push_back(1e3 * st.feedback_time_s);
      prep_ms.push_back(1e3 * st.prepare_time_s);
      qp_ms.push_back(1e3 * st.qp_time_s);
      qp_it.push_back(st.qp_iterations);
      if (st.status != SolveStatus::success) ++failures;
    }
    std::printf("%4d %5d | %9.3f %9.3f | %9.3f %9.3f | %9.3f %9.3f | %6.0f %8d\n", n,
                layout::ntx(n), quantile(step_ms, 0.5), quantile(step_ms, 0.99),
                quantile(fb_ms, 0.5), quantile(fb_ms, 0.99), quantile(prep_ms, 0.5),
                quantile(qp_ms, 0.5), quantile(qp_it, 0.5), failures);
    std::fflush(stdout);
  }
  return 0;
}
