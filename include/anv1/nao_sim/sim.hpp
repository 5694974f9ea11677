#pragma once
/// \file Everything a program serving a simulated NAO needs: the backend interface, the kinematic
/// backend and the server (the MuJoCo backend is head_world_backend.hpp, as it brings MuJoCo in).
/// Include the one header you use where you need less.

#include "anv1/nao/simulation_service.hpp"  // kSimulationService, the extra service it offers
#include "anv1/nao_sim/kinematic_backend.hpp"
#include "anv1/nao_sim/sim_backend.hpp"
#include "anv1/nao_sim/sim_server.hpp"
