#pragma once
// A fuzz input as a file, for the readers that take a path (trajectory
// CSVs, content images): an in-memory file (memfd), rewritten per input, so
// that millions of inputs touch no disk and leave nothing behind.
#include <sys/mman.h>
#include <unistd.h>

#include <string>

namespace stickies::fuzz {

class InputFile {
 public:
  InputFile() : fd_(memfd_create("stk_fz_input", 0)) {}
  ~InputFile() {
    if (fd_ >= 0) close(fd_);
  }
  /// The path of a file that holds exactly these bytes.
  std::string write(const uint8_t* data, size_t size) {
    if (fd_ < 0 || ftruncate(fd_, 0) != 0) return "/nonexistent/stk_fz_input";
    size_t done = 0;
    while (done < size) {
      const ssize_t n = pwrite(fd_, data + done, size - done, static_cast<off_t>(done));
      if (n <= 0) break;
      done += static_cast<size_t>(n);
    }
    return "/proc/self/fd/" + std::to_string(fd_);
  }

 private:
  int fd_;
};

}  // namespace stickies::fuzz
