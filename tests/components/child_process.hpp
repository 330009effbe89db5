// A child process for the multi-process tests: spawned from an argv, killed and reaped on
// destruction (SIGTERM, then SIGKILL if it does not exit).
#pragma once

#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace hqp::test {

class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig);
  // Exit status (as waitpid's), or nullopt if it is still running after `timeout`.
  std::optional<int> wait(std::chrono::milliseconds timeout);

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  int pidfd_ = -1;
};

// Removes the shared-memory segments of dead processes (`fastdds shm clean`).
void clean_shm();

// A name unique to this test process (namespaces of concurrent runs do not collide).
std::string unique_namespace(const std::string& prefix);

}  // namespace hqp::test
