#include "tonemap/adaptation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "tonemap/parameters.hpp"

namespace tonemap {

void AdaptationParams::validate() const {
  // tau = 0 means "adapt at once"; dt_max = +inf disables the cap (the parameter table's ranges).
  for (const auto& [id, value] :
       {std::pair{ParameterId::TauUp, tau_up}, std::pair{ParameterId::TauDown, tau_down},
        std::pair{ParameterId::DtMax, dt_max}}) {
    if (const auto problem = check_number(id, value))
      throw ParameterError(std::string(parameter(id).name) + ": " + *problem);
  }
}

Adaptation::Adaptation(AdaptationParams params) : params_(params) {
  params_.validate();
}

double Adaptation::luminance() const {
  return std::exp(log_state_);
}

double Adaptation::update(double target_luminance, double dt) {
  const bool valid = std::isfinite(target_luminance) && target_luminance > 0;
  if (!initialised_) {
    if (!valid) return luminance();
    initialised_ = true;
    log_state_ = log_target_ = std::log(target_luminance);
    return luminance();
  }
  if (std::isfinite(dt) && dt > 0) {
    const double step = std::min(dt, params_.dt_max);
    const double tau = log_target_ > log_state_ ? params_.tau_up : params_.tau_down;
    // state <- target + (state - target) e^(-dt/tau), written with expm1 so that tiny dt/tau
    // keeps full precision; the factor -expm1(-x) is in [0, 1], so there is no overshoot.
    // tau = 0 gives x = inf and adopts the target.
    const double x = tau > 0 ? step / tau : std::numeric_limits<double>::infinity();
    log_state_ += (log_target_ - log_state_) * -std::expm1(-x);
  }
  if (valid) log_target_ = std::log(target_luminance);
  return luminance();
}

}  // namespace tonemap
