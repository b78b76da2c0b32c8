#pragma once
// The budget of one plan as both planners spend it, so that they count and stop alike:
//  - a quality evaluation is one ray-shooting evaluation of a contact set (a sample, a search
//    point or an NLP iterate); a preform whose rays miss the object gives no contact set and
//    counts for neither planner;
//  - new work starts only while the elapsed time is below the limit minus kTimeReserveFraction
//    of it, the time both keep for the work in progress and the final evaluation of their grasp.

#include <chrono>

#include "planning/plan_request.h"

namespace trigrasp::planning::internal {

/// Share of a time limit both planners keep for the final evaluation of their grasp.
/// One IK realisation (or NLP iteration) cannot be interrupted and takes ~1-10 ms on a scan
/// (several times that on a loaded machine), so 10 % keeps a 200 ms limit within 10 %.
inline constexpr double kTimeReserveFraction = 0.1;

/// Clock and counter of one plan (not thread-safe: one per plan).
class QueryBudget {
 public:
  using Clock = std::chrono::steady_clock;

  /// Starts the clock now.
  explicit QueryBudget(const Budget& budget);

  /// Milliseconds since construction.
  double ElapsedMs() const;
  bool has_time_limit() const { return time_limit_ms_ > 0; }
  bool has_evaluation_limit() const { return max_evaluations_ > 0; }
  double time_limit_ms() const { return time_limit_ms_; }
  long max_evaluations() const { return max_evaluations_; }

  /// True while new work may start (elapsed < limit - reserve); latches time_hit() once false.
  bool TimeLeft();
  /// True while evaluations < max_evaluations (or no limit); latches evaluation_hit().
  bool EvaluationsLeft();
  /// TimeLeft() && EvaluationsLeft().
  bool Left() { return TimeLeft() && EvaluationsLeft(); }
  /// Seconds until work must stop (a day without a limit; <= 0 once passed).
  double RemainingSeconds() const;
  /// Evaluations left before the limit (a large number without one).
  long RemainingEvaluations() const;

  /// Counts n quality evaluations.
  void Count(long n = 1) { evaluations_ += n; }
  long evaluations() const { return evaluations_; }
  bool time_hit() const { return time_hit_; }
  bool evaluation_hit() const { return evaluation_hit_; }

 private:
  Clock::time_point start_;
  Clock::time_point work_deadline_;
  double time_limit_ms_ = 0;
  long max_evaluations_ = 0;
  long evaluations_ = 0;
  bool time_hit_ = false;
  bool evaluation_hit_ = false;
};

}  // namespace trigrasp::planning::internal
