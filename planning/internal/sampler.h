#pragma once
// The paper's sampler (§3.2 Steps 2-5) one sample at a time: rounds over the grasp types; per
// type a chain — one of the type's preform variants at random and a uniformly random θ within its
// bounds (Step 2), then Gaussian perturbations (perturbation × each parameter's range) around the
// best-scoring θ of the chain (Step 5), trials_per_chain samples in all. The caller evaluates
// each sample (Steps 3-4 and the hand) and returns its score.

#include <cstdint>
#include <random>
#include <vector>

#include "taxonomy/preform.h"

namespace trigrasp::planning::internal {

/// One sample of the sampler.
struct Sample {
  const taxonomy::Preform* preform = nullptr;
  taxonomy::PreformVector theta;
  bool fresh = false;  ///< First sample of its chain (a uniform θ).
};

/// State of the sampler (not thread-safe; one per plan).
class Sampler {
 public:
  /// @param preforms per grasp type (in the order tried), its variants; each non-empty. Must
  ///   outlive the sampler.
  Sampler(const std::vector<std::vector<taxonomy::Preform>>* preforms, int trials_per_chain,
          double perturbation, std::uint64_t seed);

  /// The next sample (a new chain when the current one is complete or ended).
  Sample Next();
  /// Reports the score of the sample Next() returned last.
  void Report(double score);
  /// Ends the current chain: the next sample starts a new one.
  void EndChain() { trial_ = trials_; }

  int chains() const { return chains_; }  ///< Chains started (fresh random θ).
  int rounds() const { return rounds_; }  ///< Completed passes over the types.
  long samples() const { return samples_; }

 private:
  const std::vector<std::vector<taxonomy::Preform>>* preforms_;
  int trials_;
  double perturbation_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  size_t type_ = 0;  // type of the current chain
  int trial_ = 0;
  int chains_ = 0;
  int rounds_ = 0;
  long samples_ = 0;
  const taxonomy::Preform* preform_ = nullptr;
  taxonomy::PreformVector theta_, best_theta_;
  double best_score_ = 0;
};

}  // namespace trigrasp::planning::internal
