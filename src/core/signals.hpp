#pragma once
// Graceful stop on SIGINT / SIGTERM. Long loops poll stop_requested() between steps, write their
// checkpoint and return; a second Ctrl-C stops the program at once.

namespace fast {

// Install the handlers (idempotent).
void install_stop_handlers();
bool stop_requested();
// The signal that asked first (SIGINT, SIGTERM); 0 when none did (e.g. request_stop()).
int stop_signal();
// Exit code of a program that stopped on request with work left: 128 + that signal (130 for
// Ctrl-C, 143 for SIGTERM), 130 when the stop came from request_stop().
int interrupted_exit_code();
// For tests and for programs that handle the stop and go on.
void request_stop();
void clear_stop_request();

}  // namespace fast
