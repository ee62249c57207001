#include "metapg/search/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>

namespace metapg {
namespace {

// A signal handler can reach nothing but globals; a lock-free atomic is safe to touch there.
std::atomic<bool> interrupt_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free);

void OnInterrupt(int) {
  if (interrupt_requested.exchange(true)) {
    constexpr char kMessage[] = "\ninterrupted again: stopping at once\n";
    [[maybe_unused]] const ssize_t ignored = write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    _exit(130);
  }
}

}  // namespace

struct InterruptHandler::Saved {
  struct sigaction action;
};

InterruptHandler::InterruptHandler() : saved_(new Saved) {
  interrupt_requested = false;
  struct sigaction action = {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &saved_->action);
}

InterruptHandler::~InterruptHandler() {
  sigaction(SIGINT, &saved_->action, nullptr);
  delete saved_;
}

bool InterruptHandler::Requested() { return interrupt_requested.load(); }

}  // namespace metapg
