#pragma once

// Ctrl-C during `metapg evolve` (issue 12). The first SIGINT asks the run to stop cleanly:
// the worker pool sees the request within one poll, stops its workers, puts the jobs they
// held back in the queue without counting an attempt (the job was not at fault), and throws
// Interrupted; the command says how to resume and exits 130. A second SIGINT ends the
// process at once, also with 130; the workers die with it (PR_SET_PDEATHSIG) and the next
// coordinator requeues what they held, as after a kill -9.

#include <stdexcept>
#include <string>

namespace metapg {

// Installs the SIGINT handler for its lifetime and restores the previous one after.
class InterruptHandler {
 public:
  InterruptHandler();
  ~InterruptHandler();
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;

  // Whether a SIGINT arrived since the handler was installed.
  static bool Requested();

 private:
  struct Saved;
  Saved* saved_;
};

// The run stopped on request; what() is the line for the user.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(const std::string& message, int requeued)
      : std::runtime_error(message), requeued_(requeued) {}
  // Running jobs that went back to the queue.
  int requeued() const { return requeued_; }

 private:
  int requeued_;
};

}  // namespace metapg
