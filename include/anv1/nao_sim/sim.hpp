#pragma once
/// \file Everything a program serving a simulated NAO needs from anv1::nao_sim: the backend
/// interface, the kinematic backend and the server. The MuJoCo backend is head_world_backend.hpp, in
/// anv1::nao_sim_mujoco, as it brings MuJoCo in. Include the one header you use where you need less.

#include "anv1/nao/simulation_service.hpp"  // kSimulationService, the extra service it offers
#include "anv1/nao_sim/kinematic_backend.hpp"
#include "anv1/nao_sim/sim_backend.hpp"
#include "anv1/nao_sim/sim_server.hpp"
