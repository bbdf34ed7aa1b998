#pragma once
/// @file Time sources: the simulated clock and a CPU stopwatch for charging compute time.

#include <chrono>

namespace dep {

/// Simulated time in seconds, advanced explicitly by the simulator. Planners read it through
/// PlanningContext; nothing in the library reads the wall clock for behaviour.
class SimClock {
 public:
  [[nodiscard]] double now_s() const { return now_s_; }
  void advance(double dt_s) { now_s_ += dt_s; }
  void reset(double t_s = 0.0) { now_s_ = t_s; }

 private:
  double now_s_ = 0.0;
};

/// Measures the CPU time of the calling thread (for charging planning compute to simulated time).
class CpuStopwatch {
 public:
  CpuStopwatch() { restart(); }
  void restart();
  /// CPU seconds of this thread since construction or the last restart().
  [[nodiscard]] double elapsed_s() const;

 private:
  double start_s_ = 0.0;
};

/// Thread CPU time in seconds (CLOCK_THREAD_CPUTIME_ID).
[[nodiscard]] double threadCpuTime_s();

}  // namespace dep
