// Clocks of the benchmark executables: the calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID: the time it ran,
// not the time it waited for a core) and its involuntary context switches (getrusage RUSAGE_THREAD: the times
// it was preempted).
#pragma once

#include <sys/resource.h>
#include <time.h>

namespace dcmwalk::bench {

/// [us] CPU time of the calling thread.
inline double threadCpuUs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

/// Involuntary context switches of the calling thread so far.
inline long involuntarySwitches() {
  rusage ru;
  getrusage(RUSAGE_THREAD, &ru);
  return ru.ru_nivcsw;
}

}  // namespace dcmwalk::bench
