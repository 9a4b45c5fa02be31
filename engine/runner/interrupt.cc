#include "engine/runner/interrupt.h"

#include <atomic>
#include <csignal>

namespace buckle::study {
namespace {

std::atomic<bool> g_requested{false};

extern "C" void on_signal(int signal) {
  if (g_requested.exchange(true)) {  // second signal: default action (terminate)
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}

}  // namespace

void install_interrupt_handler() {
  g_requested = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupt_requested() { return g_requested.load(std::memory_order_relaxed); }
void request_interrupt() { g_requested = true; }

}  // namespace buckle::study
