#include "crushband/io/interrupt.hpp"

#include <csignal>

namespace crushband::io {

namespace {
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void crushband_request_stop(int signal_number) { stop_signal = signal_number; }
}  // namespace

InterruptGuard::InterruptGuard() {
  stop_signal = 0;
  previous_interrupt_ = std::signal(SIGINT, crushband_request_stop);
  previous_terminate_ = std::signal(SIGTERM, crushband_request_stop);
}

InterruptGuard::~InterruptGuard() {
  std::signal(SIGINT, previous_interrupt_);
  std::signal(SIGTERM, previous_terminate_);
}

bool InterruptGuard::requested() const { return stop_signal != 0; }

int InterruptGuard::signal_number() const { return int(stop_signal); }

}  // namespace crushband::io
