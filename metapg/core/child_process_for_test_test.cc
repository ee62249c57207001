// The tests' child-process guard ends its child on every path out of a test.

#include "metapg/core/child_process_for_test.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>

namespace metapg {
namespace {

bool Exists(pid_t pid) { return kill(pid, 0) == 0 || errno != ESRCH; }

// Alive and not a zombie waiting for its new parent (init) to reap it.
bool Running(pid_t pid) {
  const std::string path = "/proc/" + std::to_string(pid) + "/stat";
  FILE* stat = std::fopen(path.c_str(), "r");
  if (stat == nullptr) return false;
  char state = 0;
  const bool read = std::fscanf(stat, "%*d %*s %c", &state) == 1;
  std::fclose(stat);
  return read && state != 'Z' && state != 'X';
}

TEST(ChildProcessForTestTest, TheDestructorKillsAndReapsARunningChild) {
  pid_t pid = 0;
  {
    ChildProcessForTest child([] { pause(); });
    pid = child.pid();
    EXPECT_TRUE(Exists(pid));
  }
  // reaped, not a zombie: the pid no longer exists at all
  EXPECT_FALSE(Exists(pid));
}

TEST(ChildProcessForTestTest, AnExceptionLeavingTheTestStillEndsTheChild) {
  pid_t pid = 0;
  try {
    ChildProcessForTest child([] { pause(); });
    pid = child.pid();
    throw std::runtime_error("an assertion helper threw");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(Exists(pid));
}

TEST(ChildProcessForTestTest, TheChildEndsItselfAtItsTimeLimit) {
  ChildProcessForTest child([] { pause(); }, {.time_limit_seconds = 1});
  const int status = child.Wait();
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGALRM);
}

TEST(ChildProcessForTestTest, ExitStatusSaysWhetherTheBodyThrew) {
  ChildProcessForTest fine([] {});
  ChildProcessForTest threw([] { throw std::runtime_error("x"); });
  EXPECT_EQ(WEXITSTATUS(fine.Wait()), 0);
  EXPECT_EQ(WEXITSTATUS(threw.Wait()), 1);
}

TEST(ChildProcessForTestTest, TheChildDoesNotWriteToTheTestsOutput) {
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const int saved = dup(STDOUT_FILENO);
  ASSERT_EQ(dup2(out[1], STDOUT_FILENO), STDOUT_FILENO);
  ChildProcessForTest child([] {
    if (write(STDOUT_FILENO, "x", 1) != 1) _exit(3);
  });
  dup2(saved, STDOUT_FILENO);
  close(saved);
  close(out[1]);
  child.Wait();
  // every writer of the pipe is gone: an empty read, not a block and not "x"
  char byte = 0;
  EXPECT_EQ(read(out[0], &byte, 1), 0);
  close(out[0]);
}

TEST(ChildProcessForTestTest, TheChildDiesWithTheProcessThatMadeIt) {
  // a middle process makes a grandchild with the guard, then is killed before its
  // destructor can run: the grandchild must go too (PR_SET_PDEATHSIG)
  int report[2];
  ASSERT_EQ(pipe(report), 0);
  ChildProcessForTest middle([&] {
    ChildProcessForTest grandchild([] { pause(); });
    const pid_t pid = grandchild.pid();
    if (write(report[1], &pid, sizeof pid) != sizeof pid) _exit(2);
    pause();
  });
  close(report[1]);
  pid_t grandchild = 0;
  ASSERT_EQ(read(report[0], &grandchild, sizeof grandchild),
            static_cast<ssize_t>(sizeof grandchild));
  close(report[0]);
  ASSERT_TRUE(middle.Signal(SIGKILL));
  middle.Wait();
  // the kernel kills the grandchild asynchronously; poll by count
  bool gone = false;
  for (int i = 0; i < 500 && !gone; ++i) {
    gone = !Running(grandchild);
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone) << "the grandchild " << grandchild << " outlived its parent";
}

}  // namespace
}  // namespace metapg
