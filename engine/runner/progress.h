#pragma once
// The progress line of long runs on stderr: done / total, rate, ETA (and a free-text tail,
// e.g. the optimizer's best F_max). On a terminal the line is redrawn in place (at most every
// 0.2 s); otherwise one line is printed per 10 % of the work, so logs stay short. Quiet
// prints nothing.

#include <chrono>
#include <string>

namespace buckle::study {

class Progress {
 public:
  Progress(std::string label, long long total, bool quiet);
  void update(long long done, const std::string& tail = "");
  void finish(const std::string& tail = "");

 private:
  std::string line(long long done, const std::string& tail) const;
  std::string label_;
  long long total_;
  bool quiet_, tty_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
  long long first_done_ = -1;  // work already done when the run started (resume)
};

// "3 min 20 s", "45 s", "1.2 h".
std::string format_duration(double seconds);

}  // namespace buckle::study
