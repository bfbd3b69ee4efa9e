#pragma once
// The stock Aravis fake GigE camera (arv-fake-gv-camera-0.8) as a child
// process of a test, on 127.0.0.1 (GVCP port 3956: one at a time, hence the
// tests' RESOURCE_LOCK). Killed by its own pid, never by name.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

namespace stickies::test {

class FakeGvCamera {
 public:
  explicit FakeGvCamera(std::string serial) : serial_(std::move(serial)) {}
  ~FakeGvCamera() { stop(); }

  /// Starts it; false when the binary cannot be run (the test then fails).
  bool start() {
    stop();
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      execlp("arv-fake-gv-camera-0.8", "arv-fake-gv-camera-0.8", "-i", "127.0.0.1", "-s", serial_.c_str(),
             static_cast<char*>(nullptr));
      _exit(127);
    }
    // It binds its sockets within a few ms; a process that exits at once
    // (missing binary, port taken) is a failure.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    int status = 0;
    if (pid_ < 0 || waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return false;
    }
    return true;
  }

  /// SIGKILL (a camera that dies mid-stream) and reap.
  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  bool running() const { return pid_ > 0; }

 private:
  std::string serial_;
  pid_t pid_ = -1;
};

}  // namespace stickies::test
