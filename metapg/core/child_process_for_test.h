#pragma once

// A forked child process for tests that ends on every exit path of the test that made it.
// A test that forks must never leave a child behind: an orphan that keeps writing holds
// ctest's output pipe open, and ctest then waits for it until its own timeout (issue 26).
// So the child
// - is killed (SIGKILL) and reaped by the destructor, also when an assertion fails or an
//   exception leaves the test body;
// - dies with the test process (PR_SET_PDEATHSIG), should that be killed itself;
// - stops itself after a time limit (alarm), whatever it is doing;
// - writes to /dev/null, not to the test's output, unless asked to keep it.

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace metapg {

class ChildProcessForTest {
 public:
  struct Options {
    int time_limit_seconds = 120;  // the child ends itself (SIGALRM) after this long
    bool keep_output = false;      // true: the child's stdout and stderr stay the test's
  };

  // Forks; the child runs `body` and exits 0, or 1 if it throws. In the parent, `body`
  // never runs.
  explicit ChildProcessForTest(const std::function<void()>& body) : ChildProcessForTest(body, {}) {}
  ChildProcessForTest(const std::function<void()>& body, Options options) {
    const pid_t parent = getpid();
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
    if (pid_ > 0) return;
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(2);  // the parent died before the line above
    if (!options.keep_output) {
      const int null = open("/dev/null", O_WRONLY);
      if (null >= 0) {
        dup2(null, STDOUT_FILENO);
        dup2(null, STDERR_FILENO);
        close(null);
      }
    }
    signal(SIGALRM, SIG_DFL);
    alarm(static_cast<unsigned>(options.time_limit_seconds));
    try {
      body();
    } catch (...) {
      _exit(1);
    }
    _exit(0);
  }
  ChildProcessForTest(const ChildProcessForTest&) = delete;
  ChildProcessForTest& operator=(const ChildProcessForTest&) = delete;
  ~ChildProcessForTest() {
    if (reaped_) return;
    kill(pid_, SIGKILL);
    while (waitpid(pid_, nullptr, 0) < 0 && errno == EINTR) {
    }
  }

  pid_t pid() const { return pid_; }
  bool Signal(int signal_number) const { return kill(pid_, signal_number) == 0; }
  // Waits for the child to end and returns its waitpid status.
  int Wait() {
    int status = 0;
    pid_t got = 0;
    while ((got = waitpid(pid_, &status, 0)) < 0 && errno == EINTR) {
    }
    if (got != pid_)
      throw std::runtime_error("waitpid failed: " + std::string(std::strerror(errno)));
    reaped_ = true;
    return status;
  }
  // The same without waiting: the status once the child has ended, else nothing.
  std::optional<int> TryWait() {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return std::nullopt;
    reaped_ = true;
    return status;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
};

}  // namespace metapg
