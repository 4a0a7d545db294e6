#include "core/interrupt.h"

#include <signal.h>

namespace washboard::core {

namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void on_interrupt(int signal_number) {
  if (g_interrupted.exchange(true)) {
    ::signal(signal_number, SIG_DFL);
    ::raise(signal_number);
  }
}

}  // namespace

const std::atomic<bool>& interrupt_flag() {
  return g_interrupted;
}

void throw_if_interrupted() {
  if (g_interrupted.load()) throw Interrupted("interrupted; no output written");
}

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace washboard::core
