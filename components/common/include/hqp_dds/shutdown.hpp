// SIGINT/SIGTERM shutdown flag. The handler only sets an atomic flag and writes one byte to a
// pipe (async-signal-safe); wait_for_shutdown() blocks on that pipe, so no loop has to poll.
#pragma once

#include <chrono>

namespace hqp {

// Installs the handlers for SIGINT and SIGTERM (idempotent).
void install_shutdown_handlers();

bool shutdown_requested();

// Sets the flag as a signal would (e.g. at the end of a scenario).
void request_shutdown();

// Blocks until shutdown is requested or the timeout elapses; returns shutdown_requested().
bool wait_for_shutdown(std::chrono::milliseconds timeout);

}  // namespace hqp
