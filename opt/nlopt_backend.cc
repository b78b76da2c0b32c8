#include "opt/nlopt_backend.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>
#include <vector>

namespace trigrasp::opt {
namespace {

std::string ResultName(int code) {
  switch (code) {
    case 1:
      return "SUCCESS";
    case 2:
      return "STOPVAL_REACHED";
    case 3:
      return "FTOL_REACHED";
    case 4:
      return "XTOL_REACHED";
    case 5:
      return "MAXEVAL_REACHED";
    case 6:
      return "MAXTIME_REACHED";
    case -1:
      return "FAILURE";
    case -2:
      return "INVALID_ARGS";
    case -3:
      return "OUT_OF_MEMORY";
    case -4:
      return "ROUNDOFF_LIMITED";
    case -5:
      return "FORCED_STOP";
    default:
      return "UNKNOWN";
  }
}

nlopt::algorithm ToNlopt(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::kBobyqa:
      return nlopt::LN_BOBYQA;
    case NloptAlgorithm::kCobyla:
      return nlopt::LN_COBYLA;
    case NloptAlgorithm::kSbplx:
      return nlopt::LN_SBPLX;
    case NloptAlgorithm::kSlsqp:
      return nlopt::LD_SLSQP;
  }
  return nlopt::LN_BOBYQA;
}

// State shared with the C-style callback of one run.
struct RunState {
  const NloptObjective* f;
  Eigen::VectorXd full;   // full variable vector (fixed entries kept)
  std::vector<int> free;  // indices of free variables
  Eigen::VectorXd grad;   // full gradient scratch
  int evaluations = 0;
  double best = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x;
  nlopt::opt* opt = nullptr;
};

double Callback(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  RunState* s = static_cast<RunState*>(data);
  for (size_t i = 0; i < s->free.size(); ++i) s->full[s->free[i]] = x[i];
  bool stop = false;
  const bool want_grad = !grad.empty();
  const double v = (*s->f)(s->full, want_grad ? &s->grad : nullptr, &stop);
  ++s->evaluations;
  if (v > s->best) {
    s->best = v;
    s->best_x = s->full;
  }
  if (want_grad) {
    // NLopt minimises: negate.
    for (size_t i = 0; i < s->free.size(); ++i) grad[i] = -s->grad[s->free[i]];
  }
  if (stop) s->opt->force_stop();
  return std::isfinite(v) ? -v : 1e10;
}

}  // namespace

std::string_view NloptAlgorithmName(NloptAlgorithm algorithm) {
  switch (algorithm) {
    case NloptAlgorithm::kBobyqa:
      return "bobyqa";
    case NloptAlgorithm::kCobyla:
      return "cobyla";
    case NloptAlgorithm::kSbplx:
      return "sbplx";
    case NloptAlgorithm::kSlsqp:
      return "slsqp";
  }
  return "unknown";
}

bool NloptBackend::is_available() { return true; }

NloptBackendDetails NloptBackend::Maximize(const NloptObjective& f, const Eigen::VectorXd& lower,
                                           const Eigen::VectorXd& upper,
                                           const NloptSettings& settings, Eigen::VectorXd* x) {
  const int n = static_cast<int>(x->size());
  if (lower.size() != n || upper.size() != n) {
    throw std::invalid_argument("NloptBackend::Maximize: lower/upper size differs from x");
  }
  for (int i = 0; i < n; ++i) {
    if (!(lower[i] <= upper[i])) {
      throw std::invalid_argument("NloptBackend::Maximize: lower > upper at index " +
                                  std::to_string(i));
    }
  }
  if (settings.max_evaluations < 1) {
    throw std::invalid_argument("NloptBackend::Maximize: max_evaluations must be >= 1");
  }
  RunState s;
  s.f = &f;
  s.full = x->cwiseMax(lower).cwiseMin(upper);
  s.grad.setZero(n);
  s.best_x = s.full;
  for (int i = 0; i < n; ++i) {
    if (upper[i] > lower[i]) s.free.push_back(i);
  }
  NloptBackendDetails details;
  if (s.free.empty()) {
    bool stop = false;
    details.best_value = f(s.full, nullptr, &stop);
    details.evaluations = 1;
    details.result_code = 4;
    details.result_name = ResultName(4);
    *x = s.full;
    return details;
  }
  const int nf = static_cast<int>(s.free.size());
  try {
    nlopt::opt opt(ToNlopt(settings.algorithm), nf);
    s.opt = &opt;
    std::vector<double> lo(nf), hi(nf), x0(nf), step(nf);
    for (int i = 0; i < nf; ++i) {
      const int k = s.free[i];
      lo[i] = lower[k];
      hi[i] = upper[k];
      x0[i] = s.full[k];
      step[i] = settings.initial_step_fraction * (upper[k] - lower[k]);
    }
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_initial_step(step);
    opt.set_maxeval(settings.max_evaluations);
    opt.set_xtol_rel(settings.xtol_rel);
    opt.set_ftol_abs(settings.ftol_abs);
    opt.set_min_objective(&Callback, &s);
    double minf = 0;
    const nlopt::result r = opt.optimize(x0, minf);
    details.result_code = static_cast<int>(r);
  } catch (const nlopt::forced_stop&) {
    details.result_code = -5;
  } catch (const nlopt::roundoff_limited&) {
    details.result_code = -4;
  } catch (const std::invalid_argument& e) {
    details.result_code = -2;
    details.message = e.what();
  } catch (const std::bad_alloc& e) {
    details.result_code = -3;
    details.message = e.what();
  } catch (const std::exception& e) {
    details.result_code = -1;
    details.message = e.what();
  }
  details.result_name = ResultName(details.result_code);
  details.evaluations = s.evaluations;
  details.best_value = s.best;
  *x = s.best_x;
  return details;
}

}  // namespace trigrasp::opt
