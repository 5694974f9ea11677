// ScopedInterrupt: SIGINT / SIGTERM raise a flag.
#include "anv1/nao/scoped_interrupt.hpp"

#include <csignal>
#include <stdexcept>

namespace anv1::nao {

namespace {
std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_installed{false};
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};
extern "C" void on_sigint(int) { g_interrupted.store(true); }
}  // namespace

ScopedInterrupt::ScopedInterrupt() {
  if (g_installed.exchange(true)) throw std::logic_error("ScopedInterrupt: one at a time");
  g_interrupted.store(false);
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking poll returns EINTR and rechecks the flag
  ::sigaction(SIGINT, &sa, &g_previous_int);
  ::sigaction(SIGTERM, &sa, &g_previous_term);
}

ScopedInterrupt::~ScopedInterrupt() {
  ::sigaction(SIGINT, &g_previous_int, nullptr);
  ::sigaction(SIGTERM, &g_previous_term, nullptr);
  g_installed.store(false);
}

const std::atomic<bool>& ScopedInterrupt::flag() const { return g_interrupted; }

}  // namespace anv1::nao
