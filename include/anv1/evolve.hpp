#pragma once
/// \file Everything of the evolution core (header-only; Eigen and the standard library).
#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/batchu_strategy.hpp"
#include "anv1/evolve/genome_io.hpp"
#include "anv1/evolve/loop.hpp"
#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/operators.hpp"
#include "anv1/evolve/partitioned_task.hpp"
#include "anv1/evolve/population.hpp"
#include "anv1/evolve/records.hpp"
#include "anv1/evolve/resistance.hpp"
#include "anv1/evolve/strategy.hpp"
#include "anv1/evolve/task.hpp"
