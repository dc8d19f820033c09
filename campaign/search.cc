#include "campaign/search.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <stdexcept>

#include "campaign/random.h"

namespace cablesim::campaign {

namespace {

const std::vector<std::string> kGlobal = {"GN_DIRECT", "GN_DIRECT_L", "GN_DIRECT_L_RAND",
                                          "GN_CRS2_LM", "GN_ISRES", "GN_ESCH"};
const std::vector<std::string> kLocal = {"LN_SBPLX", "LN_NELDERMEAD", "LN_BOBYQA", "LN_COBYLA", "LN_NEWUOA_BOUND"};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& a : v) s += (s.empty() ? "" : ", ") + a;
  return s;
}

// the search state shared with NLopt's callback: the box, the cache of
// distinct points, the budget, and the first exception the objective threw
struct State {
  const std::vector<double>& lo;
  const std::vector<double>& hi;
  const Objective& f;
  const SearchOptions& opt;
  const std::atomic<bool>* stop;
  SearchResult& res;
  std::map<std::vector<double>, double> cache;  // normalised point -> value
  nlopt_opt current = nullptr;
  bool local = false;
  int limit = 0;                                // distinct evaluations allowed so far
  std::exception_ptr error;
};

double callback(unsigned n, const double* u, double* grad, void* data) {
  auto& s = *static_cast<State*>(data);
  (void)grad;  // derivative-free algorithms only
  const std::vector<double> key(u, u + n);
  if (const auto it = s.cache.find(key); it != s.cache.end()) return it->second;
  if (s.res.evaluations() >= s.limit || (s.stop && s.stop->load())) {
    s.res.stopped |= s.stop && s.stop->load();
    nlopt_force_stop(s.current);
    return HUGE_VAL;
  }
  std::vector<double> x(n);
  for (unsigned d = 0; d < n; ++d) x[d] = s.lo[d] + std::clamp(u[d], 0.0, 1.0) * (s.hi[d] - s.lo[d]);
  double v = 0;
  try {
    v = s.f(x);
    if (!std::isfinite(v)) throw std::runtime_error("the objective returned a non-finite value");
  } catch (...) {
    s.error = std::current_exception();
    nlopt_force_stop(s.current);
    return HUGE_VAL;
  }
  s.cache.emplace(key, v);
  s.res.history.push_back({x, v, s.local});
  (s.local ? s.res.local_evaluations : s.res.global_evaluations)++;
  if (s.res.best < 0 || v < s.res.history[s.res.best].value) s.res.best = s.res.evaluations() - 1;
  return v;
}

// one phase: an NLopt run on the unit box from u0, ending at `limit` distinct points
std::string run_phase(State& s, const std::string& algorithm, std::vector<double>& u0, bool local) {
  const unsigned n = static_cast<unsigned>(u0.size());
  nlopt_opt o = nlopt_create(nlopt_algorithm_from_string(algorithm.c_str()), n);
  if (!o) throw std::runtime_error("NLopt cannot create " + algorithm);
  const std::vector<double> zeros(n, 0.0), ones(n, 1.0);
  nlopt_set_lower_bounds(o, zeros.data());
  nlopt_set_upper_bounds(o, ones.data());
  nlopt_set_min_objective(o, callback, &s);
  // cache hits cost no budget; this bounds NLopt's own count of calls
  nlopt_set_maxeval(o, 20 * s.opt.budget);
  if (s.opt.stop_below) nlopt_set_stopval(o, *s.opt.stop_below);
  if (local) {
    nlopt_set_initial_step1(o, s.opt.local_step);
    nlopt_set_xtol_rel(o, 0.0);
    std::vector<double> xtol(n, s.opt.local_xtol);
    nlopt_set_xtol_abs(o, xtol.data());
  }
  s.current = o;
  s.local = local;
  double fmin = 0;
  nlopt_srand(s.opt.seed);
  const nlopt_result r = nlopt_optimize(o, u0.data(), &fmin);
  nlopt_destroy(o);
  s.current = nullptr;
  if (s.error) std::rethrow_exception(s.error);
  if (r == NLOPT_FORCED_STOP) return s.res.stopped ? "stopped" : "budget";
  return nlopt_result_to_string(r);
}

void check_box(const std::vector<double>& lo, const std::vector<double>& hi) {
  if (lo.empty() || lo.size() != hi.size()) throw std::invalid_argument("search box: needs lo and hi of equal, non-zero size");
  for (size_t d = 0; d < lo.size(); ++d) {
    if (!(std::isfinite(lo[d]) && std::isfinite(hi[d]) && lo[d] < hi[d])) {
      throw std::invalid_argument("search box: dimension " + std::to_string(d) + " needs finite lo < hi");
    }
  }
}

}  // namespace

void SearchOptions::validate() const {
  if (budget < 1) throw std::invalid_argument("budget must be at least 1");
  if (std::find(kGlobal.begin(), kGlobal.end(), global) == kGlobal.end()) {
    throw std::invalid_argument("global algorithm '" + global + "' is not one of " + joined(kGlobal));
  }
  if (std::find(kLocal.begin(), kLocal.end(), local) == kLocal.end()) {
    throw std::invalid_argument("local algorithm '" + local + "' is not one of " + joined(kLocal));
  }
  if (!(global_share > 0 && global_share <= 1)) throw std::invalid_argument("global_share must be in (0, 1]");
  if (!(local_step > 0 && local_step <= 1)) throw std::invalid_argument("local_step must be in (0, 1]");
  if (!(local_xtol > 0 && local_xtol < local_step)) throw std::invalid_argument("local_xtol must be in (0, local_step)");
  if (stop_below && !std::isfinite(*stop_below)) throw std::invalid_argument("stop_below must be finite");
}

SearchResult minimise(const std::vector<double>& lo, const std::vector<double>& hi, const Objective& f,
                      const SearchOptions& opt, const std::atomic<bool>* stop) {
  opt.validate();
  check_box(lo, hi);
  SearchResult res;
  State s{lo, hi, f, opt, stop, res, {}, nullptr, false, 0, nullptr};
  // global phase from the centre of the box
  std::vector<double> u(lo.size(), 0.5);
  s.limit = std::max(1, static_cast<int>(std::floor(opt.global_share * opt.budget)));
  res.global_result = run_phase(s, opt.global, u, false);
  const bool done = res.stopped || (opt.stop_below && res.value() < *opt.stop_below);
  if (done || res.evaluations() >= opt.budget || res.best < 0) return res;
  // local refinement from the best point so far, with the rest of the budget
  for (size_t d = 0; d < lo.size(); ++d) u[d] = (res.history[res.best].x[d] - lo[d]) / (hi[d] - lo[d]);
  s.limit = opt.budget;
  res.local_result = run_phase(s, opt.local, u, true);
  return res;
}

SearchResult random_search(const std::vector<double>& lo, const std::vector<double>& hi, const Objective& f,
                           int n, unsigned seed, const std::atomic<bool>* stop) {
  check_box(lo, hi);
  SearchResult res;
  for (int k = 0; k < n; ++k) {
    if (stop && stop->load()) {
      res.stopped = true;
      break;
    }
    std::vector<double> x(lo.size());
    for (size_t d = 0; d < lo.size(); ++d) x[d] = lo[d] + unit_draw(seed, k, d, 0) * (hi[d] - lo[d]);
    const double v = f(x);
    if (!std::isfinite(v)) throw std::runtime_error("the objective returned a non-finite value");
    res.history.push_back({x, v, false});
    res.global_evaluations++;
    if (res.best < 0 || v < res.history[res.best].value) res.best = k;
  }
  return res;
}

}  // namespace cablesim::campaign
