#include "hqp_dds/shutdown.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <mutex>

namespace hqp {
namespace {

std::atomic<bool> g_requested{false};
int g_pipe[2] = {-1, -1};
std::once_flag g_once;

void wake() {
  if (g_pipe[1] >= 0) {
    const char byte = 1;
    const ssize_t ignored = ::write(g_pipe[1], &byte, 1);  // non-blocking; a full pipe is fine
    (void)ignored;
  }
}

void on_signal(int) {
  g_requested.store(true);
  wake();
}

void make_pipe() {
  if (::pipe(g_pipe) != 0) return;
  for (int fd : g_pipe) {
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    ::fcntl(fd, F_SETFD, FD_CLOEXEC);
  }
}

}  // namespace

void install_shutdown_handlers() {
  std::call_once(g_once, [] {
    make_pipe();
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
  });
}

bool shutdown_requested() { return g_requested.load(); }

void request_shutdown() {
  g_requested.store(true);
  wake();
}

bool wait_for_shutdown(std::chrono::milliseconds timeout) {
  install_shutdown_handlers();
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!g_requested.load()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{g_pipe[0], POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) > 0) {
      char buf[16];
      while (::read(g_pipe[0], buf, sizeof buf) > 0) {
      }
    }
  }
  return g_requested.load();
}

}  // namespace hqp
