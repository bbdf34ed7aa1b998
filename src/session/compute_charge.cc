#include "dep/session/compute_charge.h"

#include "dep/core/config_error.h"

namespace dep {

void ComputeChargeParams::validate(const std::string& prefix) const {
  requirePositive(scale, prefix + ".scale");
  requireNonNegative(fixed_s, prefix + ".fixed_s");
}

ComputeCharger::ComputeCharger(const ComputeChargeParams& params) : params_(params) {
  params_.validate();
}

double ComputeCharger::charge(double cpu_s) {
  const double c = params_.mode == ComputeChargeParams::Mode::kDeterministic
                       ? params_.fixed_s
                       : cpu_s * params_.scale;
  total_charged_s_ += c;
  total_cpu_s_ += cpu_s;
  return c;
}

}  // namespace dep
