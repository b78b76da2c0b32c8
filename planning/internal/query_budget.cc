#include "planning/internal/query_budget.h"

#include <limits>

namespace trigrasp::planning::internal {

QueryBudget::QueryBudget(const Budget& budget)
    : start_(Clock::now()),
      time_limit_ms_(budget.time_limit_ms),
      max_evaluations_(budget.max_evaluations) {
  // No limit: a deadline a day away.
  const double work_ms =
      time_limit_ms_ > 0 ? (1.0 - kTimeReserveFraction) * time_limit_ms_ : 86400e3;
  work_deadline_ = start_ + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double, std::milli>(work_ms));
}

double QueryBudget::ElapsedMs() const {
  return std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
}

bool QueryBudget::TimeLeft() {
  if (!time_hit_ && Clock::now() >= work_deadline_) time_hit_ = true;
  return !time_hit_;
}

bool QueryBudget::EvaluationsLeft() {
  if (!evaluation_hit_ && max_evaluations_ > 0 && evaluations_ >= max_evaluations_) {
    evaluation_hit_ = true;
  }
  return !evaluation_hit_;
}

double QueryBudget::RemainingSeconds() const {
  return std::chrono::duration<double>(work_deadline_ - Clock::now()).count();
}

long QueryBudget::RemainingEvaluations() const {
  if (max_evaluations_ <= 0) return std::numeric_limits<long>::max() / 2;
  return max_evaluations_ - evaluations_;
}

}  // namespace trigrasp::planning::internal
