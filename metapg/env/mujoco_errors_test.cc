#include "metapg/env/mujoco_errors.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "metapg/core/error.h"
#include "metapg/env/mujoco_model.h"

namespace metapg {
namespace {

namespace fs = std::filesystem;

constexpr char kPendulumXml[] = R"(<mujoco>
  <worldbody>
    <body>
      <joint type="hinge"/>
      <geom type="capsule" fromto="0 0 0 0 0 1" size="0.05"/>
    </body>
  </worldbody>
</mujoco>)";

// Runs `body` in a fresh temporary working directory with stdout and stderr sent to a file;
// returns what was written there, and whether MuJoCo's log file appeared in the directory.
struct Captured {
  std::string output;
  bool log_file = false;
};
Captured RunQuietlyChecked(const std::function<void()>& body) {
  const fs::path old_cwd = fs::current_path();
  const fs::path dir =
      fs::temp_directory_path() / ("mujoco_errors_test." + std::to_string(getpid()));
  fs::create_directories(dir);
  fs::current_path(dir);
  const fs::path out_path = dir / "output.txt";
  std::fflush(stdout);
  std::fflush(stderr);
  const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  const int saved_out = dup(1), saved_err = dup(2);
  dup2(out, 1);
  dup2(out, 2);
  close(out);
  body();
  std::fflush(stdout);
  std::fflush(stderr);
  dup2(saved_out, 1);
  dup2(saved_err, 2);
  close(saved_out);
  close(saved_err);
  Captured captured;
  std::stringstream text;
  text << std::ifstream(out_path).rdbuf();
  captured.output = text.str();
  captured.log_file = fs::exists(dir / "MUJOCO_LOG.TXT");
  fs::current_path(old_cwd);
  fs::remove_all(dir);
  return captured;
}

TEST(MujocoErrorsTest, EngineErrorAfterCompileIsAnExceptionWithItsReason) {
  std::string reason;
  const Captured captured = RunQuietlyChecked([&] {
    MjModelPtr model = CompileModel(kPendulumXml, "pendulum");
    model->nstack = 10;  // far too small for one forward pass
    MjDataPtr data = MakeData(model.get());
    try {
      mj_forward(model.get(), data.get());
    } catch (const MujocoError& e) {
      reason = e.what();
    }
  });
  EXPECT_EQ(reason, "MuJoCo error: Stack overflow");
  EXPECT_EQ(captured.output, "") << "MuJoCo printed to the terminal";
  EXPECT_FALSE(captured.log_file) << "MuJoCo wrote MUJOCO_LOG.TXT into the working directory";
}

TEST(MujocoErrorsTest, ModelTheEngineCannotRunFailsToCompileWithItsReason) {
  std::string xml = kPendulumXml;
  xml.replace(xml.find("<worldbody>"), 0, "<size nstack=\"10\"/>");
  std::string reason;
  const Captured captured = RunQuietlyChecked([&] {
    try {
      CompileModel(xml, "tiny_stack");
    } catch (const MujocoError& e) {
      reason = e.what();
    }
  });
  EXPECT_NE(reason.find("MuJoCo could not compile tiny_stack.xml"), std::string::npos) << reason;
  EXPECT_NE(reason.find("Stack overflow"), std::string::npos) << reason;
  EXPECT_EQ(captured.output, "");
  EXPECT_FALSE(captured.log_file);
}

TEST(MujocoErrorsTest, ModelErrorStaysAnInternalError) {
  EXPECT_THROW(CompileModel("<mujoco><worldbody><bogus/></worldbody></mujoco>", "bad"),
               InternalError);
}

// What the issue saw: under a memory limit, mj_makeData's allocation fails. Our handler turns
// it into an exception instead of "Press Enter to exit ..." and exit(1). In a child process,
// since the limit is process-wide.
TEST(MujocoErrorsTest, OutOfMemoryIsAnExceptionNotAnExit) {
  MjModelPtr model = CompileModel(kPendulumXml, "pendulum");
  model->nstack = INT_MAX / 2;  // 8 GB of stack, over the child's limit
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const rlimit limit{rlim_t{1} << 30, rlim_t{1} << 30};
    setrlimit(RLIMIT_AS, &limit);
    try {
      MakeData(model.get());
    } catch (const MujocoError& e) {
      _exit(std::string(e.what()) == "MuJoCo error: Could not allocate memory" ? 0 : 11);
    } catch (...) {
      _exit(12);
    }
    _exit(13);  // allocated after all
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "11: another message, 12: another exception, 13: no error";
}

// The handlers are process-wide and keep no state: errors raised on many threads at once each
// reach their own thread, with their own text.
TEST(MujocoErrorsTest, ErrorsOnManyThreadsEachReachTheirOwnThread) {
  InstallMujocoHandlers();
  constexpr int kThreads = 8;
  std::vector<std::string> caught(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&caught, i] {
      for (int k = 0; k < 200; ++k) {
        try {
          mju_error_i("thread %d", i);
        } catch (const MujocoError& e) {
          caught[i] = e.what();
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (int i = 0; i < kThreads; ++i)
    EXPECT_EQ(caught[i], "MuJoCo error: thread " + std::to_string(i));
}

TEST(MujocoErrorsTest, WarningsPrintNothingAndLeaveNoLogFile) {
  InstallMujocoHandlers();
  const Captured captured = RunQuietlyChecked([] { mju_warning("a warning"); });
  EXPECT_EQ(captured.output, "");
  EXPECT_FALSE(captured.log_file);
}

}  // namespace
}  // namespace metapg
