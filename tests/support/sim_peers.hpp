#pragma once
// What the simulator's tests watch a peer with: a condition polled to a deadline, and whether the
// server has closed a raw connection.
#include <chrono>
#include <functional>
#include <string>
#include <thread>

#include "anv1/nao/errors.hpp"
#include "anv1/nao/transport.hpp"

namespace anv1::test {

/// Polls `done` every 10 ms for up to `limit`; true once it holds.
inline bool within(std::chrono::milliseconds limit, const std::function<bool()>& done) {
  const auto end = nao::Clock::now() + limit;
  while (nao::Clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

/// True when the server has closed `t` (EOF), waiting up to `limit`.
inline bool closed_by_server(nao::TcpStream& t, std::chrono::milliseconds limit) {
  std::string out;
  try {
    t.read_exact(out, 1, nao::Clock::now() + limit, "byte");
  } catch (const nao::NetworkError&) {
    return true;
  } catch (const nao::TimeoutError&) {
  }
  return false;
}

}  // namespace anv1::test
