#include "crushband/io/interrupt.hpp"

#include <csignal>

namespace crushband::io {

namespace {
volatile std::sig_atomic_t interrupt_requested = 0;
extern "C" void crushband_request_interrupt(int) { interrupt_requested = 1; }
}  // namespace

InterruptGuard::InterruptGuard() {
  interrupt_requested = 0;
  previous_ = std::signal(SIGINT, crushband_request_interrupt);
}

InterruptGuard::~InterruptGuard() { std::signal(SIGINT, previous_); }

bool InterruptGuard::requested() const { return interrupt_requested != 0; }

}  // namespace crushband::io
