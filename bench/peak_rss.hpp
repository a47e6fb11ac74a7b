#pragma once
// The process's peak memory, measured per case by resetting the peak before it (Linux).

#include <fstream>
#include <string>

namespace bench {

/// Peak resident set size of this process [MiB] since the last reset_peak_rss() (VmHWM of
/// /proc/self/status), or -1 if unknown.
inline double peak_rss_mib() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024;  // "VmHWM:  123456 kB"
  return -1;
}

/// Restarts the peak of peak_rss_mib() from the current RSS (Linux ≥ 4.0: clear_refs "5").
inline void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }

}  // namespace bench
