#include "engine/runner/progress.h"

#include <cstdio>
#include <unistd.h>

namespace buckle::study {

std::string format_duration(double s) {
  char b[64];
  if (!(s >= 0) || s > 1e8) return "?";
  if (s < 1) std::snprintf(b, sizeof b, "%.0f ms", 1e3 * s);
  else if (s < 60) std::snprintf(b, sizeof b, "%.1f s", s);
  else if (s < 3600) std::snprintf(b, sizeof b, "%d min %02d s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

Progress::Progress(std::string label, long long total, bool quiet)
    : label_(std::move(label)), total_(total), quiet_(quiet), tty_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

std::string Progress::line(long long done, const std::string& tail) const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const long long new_done = done - first_done_;
  const double rate = elapsed > 0 ? new_done / elapsed : 0;
  const double eta = rate > 0 ? (total_ - done) / rate : -1;
  char b[256];
  if (new_done == 0 && done >= total_) {  // a resume of finished work: no rate to speak of
    std::snprintf(b, sizeof b, "%s %lld/%lld (100 %%), complete: nothing left to compute", label_.c_str(), done,
                  total_);
    return std::string(b) + (tail.empty() ? "" : ", " + tail);
  }
  std::snprintf(b, sizeof b, "%s %lld/%lld (%.0f %%), %.2f/s, ETA %s", label_.c_str(), done, total_,
                total_ > 0 ? 100.0 * done / total_ : 100.0, rate, eta >= 0 ? format_duration(eta).c_str() : "?");
  return std::string(b) + (tail.empty() ? "" : ", " + tail);
}

void Progress::update(long long done, const std::string& tail) {
  if (quiet_) return;
  if (first_done_ < 0) first_done_ = done;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (std::chrono::duration<double>(now - last_draw_).count() < 0.2 && done < total_) return;
    last_draw_ = now;
    std::fprintf(stderr, "\r%s\033[K", line(done, tail).c_str());
  } else {
    const int decile = total_ > 0 ? static_cast<int>(10 * done / total_) : 10;
    if (decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(stderr, "%s\n", line(done, tail).c_str());
  }
  std::fflush(stderr);
}

void Progress::finish(const std::string& tail) {
  if (quiet_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s%s done in %s%s%s\n", tty_ ? "\r\033[K" : "", label_.c_str(),
               format_duration(elapsed).c_str(), tail.empty() ? "" : ", ", tail.c_str());
}

}  // namespace buckle::study
