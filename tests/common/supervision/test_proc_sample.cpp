// sampleProcess (common/supervision/proc_sample.h): the whole process's
// state decides, so a service whose receive thread waits for a CPU while its
// main thread sleeps is not called hung. First on a /proc tree written by
// the test (every combination, deterministic), then on real processes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "supervision/proc_sample.h"

namespace stickies::supervision {
namespace {

namespace fs = std::filesystem;
using State = ProcSample::State;

/// A /proc tree under a temporary directory: process `pid` with the given
/// thread states (the first is the main thread, tid == pid).
class FakeProc {
 public:
  FakeProc() : root_(fs::temp_directory_path() / ("stickies-proc-" + std::to_string(getpid()))) {
    fs::remove_all(root_);
  }
  ~FakeProc() { fs::remove_all(root_); }
  void process(int pid, const std::string& states, long long main_cpu_ns) {
    const fs::path dir = root_ / std::to_string(pid);
    fs::create_directories(dir / "task");
    write(dir / "stat", pid, states[0]);
    std::ofstream(dir / "schedstat") << main_cpu_ns << " 0 1\n";
    for (size_t k = 0; k < states.size(); ++k) {
      const int tid = pid + static_cast<int>(k);
      fs::create_directories(dir / "task" / std::to_string(tid));
      write(dir / "task" / std::to_string(tid) / "stat", tid, states[k]);
    }
  }
  std::string root() const { return root_.string(); }

 private:
  static void write(const fs::path& p, int id, char state) {
    // A command name with a space and a parenthesis, as /proc allows.
    std::ofstream(p) << id << " (lcm (rx) x) " << state << " 1 1 1 0 -1 0 0 0 0 0 17 4 0 0 20 0 3 0\n";
  }
  fs::path root_;
};

TEST(ProcSample, ParsesStateAndTicksPastAnOddCommandName) {
  FakeProc f;
  f.process(100, "S", 5);
  const ProcStat st = readProcStat(f.root() + "/100/stat");
  EXPECT_EQ(st.state, 'S');
  EXPECT_EQ(st.cpu_ticks, 21);  // utime 17 + stime 4
}

TEST(ProcSample, AllThreadsAsleepIsSleepingWithTheMainThreadsCpu) {
  FakeProc f;
  f.process(100, "SSS", 123456);
  const ProcSample s = sampleProcess(100, f.root());
  EXPECT_EQ(s.state, State::kSleeping);
  EXPECT_EQ(s.cpu_ns, 123456);
}

TEST(ProcSample, AReceiveThreadWaitingForACpuMakesItRunning) {
  FakeProc f;
  f.process(100, "SR", 1);  // main thread in poll, LCM's receive thread runnable
  EXPECT_EQ(sampleProcess(100, f.root()).state, State::kRunning);
  f.process(200, "SSSR", 1);
  EXPECT_EQ(sampleProcess(200, f.root()).state, State::kRunning);
}

TEST(ProcSample, AStoppedMainThreadIsStoppedWhateverTheOthersSay) {
  FakeProc f;
  f.process(100, "TR", 1);
  EXPECT_EQ(sampleProcess(100, f.root()).state, State::kStopped);
  f.process(200, "tS", 1);
  EXPECT_EQ(sampleProcess(200, f.root()).state, State::kStopped);
}

TEST(ProcSample, AGoneOrZombieProcessIsGone) {
  FakeProc f;
  EXPECT_EQ(sampleProcess(100, f.root()).state, State::kGone);
  f.process(300, "Z", 1);
  EXPECT_EQ(sampleProcess(300, f.root()).state, State::kGone);
}

/// Forks a child that runs `body` and then sleeps until killed.
template <class F>
pid_t forkChild(F body) {
  const pid_t pid = fork();
  if (pid == 0) {
    body();
    for (;;) pause();
  }
  return pid;
}

void reap(pid_t pid) {
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

/// Samples until `want` is seen or 2 s pass (a child needs a moment to start).
State waitFor(pid_t pid, State want) {
  State s = State::kGone;
  for (int k = 0; k < 200 && (s = sampleProcess(pid).state) != want; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return s;
}

TEST(ProcSampleLive, ASleepingProcessIsSleeping) {
  const pid_t pid = forkChild([] {});
  ASSERT_GT(pid, 0);
  EXPECT_EQ(waitFor(pid, State::kSleeping), State::kSleeping);
  reap(pid);
}

TEST(ProcSampleLive, ASpinningSecondThreadMakesASleepingMainThreadRunning) {
  const pid_t pid = forkChild([] {
    std::thread([] {
      for (;;) std::atomic_signal_fence(std::memory_order_seq_cst);
    }).detach();
  });
  ASSERT_GT(pid, 0);
  // The main thread is asleep in pause() (the old rule read only that) ...
  char main_state = 0;
  for (int k = 0; k < 200 && (main_state = readProcStat(pid).state) != 'S'; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(main_state, 'S');
  // ... and the process runs.
  EXPECT_EQ(sampleProcess(pid).state, State::kRunning);
  kill(pid, SIGSTOP);
  EXPECT_EQ(waitFor(pid, State::kStopped), State::kStopped);
  reap(pid);
}

}  // namespace
}  // namespace stickies::supervision
