#pragma once
/// @file Charging planning compute to simulated time.

#include <string>

namespace dep {

/// How much simulated time a planning call costs. The vehicle keeps flying its current trajectory
/// (or hovers) while that time passes, as a real onboard computer would.
struct ComputeChargeParams {
  /// kMeasured: charge the call's measured thread CPU time x scale. kDeterministic: charge a fixed
  /// amount per call, so results do not depend on the machine.
  enum class Mode { kMeasured, kDeterministic };
  Mode mode = Mode::kMeasured;
  double scale = 1.0;     ///< kMeasured multiplier, default 1 (this CPU = the onboard CPU)
  double fixed_s = 0.05;  ///< kDeterministic charge per call [s], default 0.05
  void validate(const std::string& prefix = "compute") const;
};

/// Converts measured compute into simulated seconds and keeps the totals.
class ComputeCharger {
 public:
  explicit ComputeCharger(const ComputeChargeParams& params);
  /// Simulated seconds to charge for one call that took `cpu_s` seconds of CPU time; adds it and
  /// the CPU time to the totals.
  double charge(double cpu_s);
  [[nodiscard]] double totalCharged_s() const { return total_charged_s_; }
  [[nodiscard]] double totalCpu_s() const { return total_cpu_s_; }
  [[nodiscard]] const ComputeChargeParams& params() const { return params_; }

 private:
  ComputeChargeParams params_;
  double total_charged_s_ = 0.0;
  double total_cpu_s_ = 0.0;
};

}  // namespace dep
