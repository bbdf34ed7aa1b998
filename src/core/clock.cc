#include "dep/core/clock.h"

#include <ctime>

namespace dep {

double threadCpuTime_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void CpuStopwatch::restart() { start_s_ = threadCpuTime_s(); }

double CpuStopwatch::elapsed_s() const { return threadCpuTime_s() - start_s_; }

}  // namespace dep
