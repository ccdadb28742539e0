#include "ermcsi/core/interrupt.h"

#include <atomic>
#include <csignal>

namespace ermcsi {
namespace {
// A lock-free atomic is the only thing a signal handler may touch portably.
std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "signal handler needs a lock-free flag");

extern "C" void ermcsi_on_sigint(int) {
  g_interrupted.store(true, std::memory_order_relaxed);
  std::signal(SIGINT, SIG_DFL);
}
}  // namespace

void install_interrupt_handler() { std::signal(SIGINT, ermcsi_on_sigint); }
bool interrupt_requested() { return g_interrupted.load(std::memory_order_relaxed); }
void request_interrupt() { g_interrupted.store(true, std::memory_order_relaxed); }
void clear_interrupt() { g_interrupted.store(false, std::memory_order_relaxed); }

}  // namespace ermcsi
