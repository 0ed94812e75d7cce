#include "framework/runtime/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cstring>

namespace hitch::rt {

std::vector<std::string> apply_realtime_settings(const RealtimeSettings& settings) {
  std::vector<std::string> warnings;
  if (settings.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    warnings.push_back(std::string("mlockall refused: ") + std::strerror(errno) + "; pages may fault on the cyclic path");
  }
  if (settings.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(settings.cpu, &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (rc != 0) {
      warnings.push_back("CPU affinity " + std::to_string(settings.cpu) + " refused: " + std::strerror(rc));
    }
  }
  if (settings.fifo_priority > 0) {
    sched_param param{};
    param.sched_priority = settings.fifo_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (rc != 0) {
      warnings.push_back("SCHED_FIFO priority " + std::to_string(settings.fifo_priority) + " refused: " +
                         std::strerror(rc) + "; running with the default policy");
    }
  }
  return warnings;
}

}  // namespace hitch::rt
