#include "planning/internal/sampler.h"

#include <algorithm>
#include <limits>

namespace trigrasp::planning::internal {

Sampler::Sampler(const std::vector<std::vector<taxonomy::Preform>>* preforms, int trials_per_chain,
                 double perturbation, std::uint64_t seed)
    : preforms_(preforms),
      trials_(trials_per_chain),
      perturbation_(perturbation),
      rng_(seed),
      trial_(trials_per_chain) {}

Sample Sampler::Next() {
  Sample s;
  if (trial_ >= trials_) {
    // Step 2: the next type, a random variant and a random θ within the bounds.
    if (chains_ > 0) {
      ++type_;
      if (type_ >= preforms_->size()) {
        type_ = 0;
        ++rounds_;
      }
    }
    const std::vector<taxonomy::Preform>& variants = (*preforms_)[type_];
    preform_ = &variants[std::min<size_t>(variants.size() - 1,
                                          static_cast<size_t>(unit_(rng_) * variants.size()))];
    const taxonomy::PreformVector lo = preform_->lower(), hi = preform_->upper();
    theta_.resize(preform_->num_params());
    for (int k = 0; k < theta_.size(); ++k) theta_[k] = lo[k] + unit_(rng_) * (hi[k] - lo[k]);
    best_theta_ = theta_;
    best_score_ = -std::numeric_limits<double>::infinity();
    trial_ = 0;
    ++chains_;
    s.fresh = true;
  } else {
    // Step 5: perturb the chain's best θ slightly.
    const taxonomy::PreformVector lo = preform_->lower(), hi = preform_->upper();
    for (int k = 0; k < theta_.size(); ++k) {
      theta_[k] = best_theta_[k] + perturbation_ * (hi[k] - lo[k]) * gauss_(rng_);
    }
    theta_ = preform_->Clamp(theta_);
  }
  ++trial_;
  ++samples_;
  s.preform = preform_;
  s.theta = theta_;
  return s;
}

void Sampler::Report(double score) {
  if (score > best_score_) {
    best_score_ = score;
    best_theta_ = theta_;
  }
}

}  // namespace trigrasp::planning::internal
