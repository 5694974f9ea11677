#pragma once
// The simulator settings the NAO tests serve on: loopback, on a port the kernel picks.
#include "anv1/nao_sim/sim_server.hpp"

namespace anv1::test {

inline nao::SimServerConfig loopback() {
  nao::SimServerConfig c;
  c.listen = "tcp://127.0.0.1:0";
  return c;
}

}  // namespace anv1::test
