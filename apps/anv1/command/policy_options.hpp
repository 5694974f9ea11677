#pragma once
/// \file The flags that choose a command's control net, written once: --policy (feedforward or
/// recurrent), --history (past inputs the net sees besides the current one) and --memory-init (the
/// initial range of the weights that read the memory), their table rows, and the functions that turn
/// them into the net's memory (MlpMemory, anv1/evolve/mlp.hpp) and its initialisation.

#include <stdexcept>
#include <string>

#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/operators.hpp"
#include "enums.hpp"
#include "option_table.hpp"

namespace anv1::cli {

/// What the policy flags set; a command's options struct derives from it.
struct PolicySettings {
  PolicyKind policy = PolicyKind::Feedforward;
  int history = 0;  ///< past inputs besides the current one, 0..kMaxMlpHistory
  double memory_init = InitConfig{}.memory_scale;  ///< InitConfig::memory_scale
};

/// The table row of `flag` (--policy, --history).
template <class O>
OptionSpec<O> policy_option(const std::string& flag) {
  if (flag == "--policy")
    return option<O>(flag, "policy", &PolicySettings::policy,
                     "Control net: feedforward (each step from its input alone) or recurrent (an Elman net: the "
                     "hidden layer's last values feed back; its state resets each episode)");
  if (flag == "--history")
    return option<O>(flag, "history", &PolicySettings::history,
                     "Past inputs the control net sees besides the current one (0.." + std::to_string(kMaxMlpHistory) +
                         "; the window empties each episode)")
        .field("MlpShape.memory.history")
        .field("TrackConfig.memory.history");
  if (flag == "--memory-init")
    return option<O>(flag, "memory_init", &PolicySettings::memory_init,
                     "Initial range of the weights that read the net's memory, as a multiple of the other "
                     "weights' (0: they start at 0 and every initial net acts feedforward)")
        .field("Anv1Config.init.memory_scale")
        .field("BatchuConfig.init.memory_scale");
  throw std::logic_error("policy_option: no policy option " + flag);
}

/// The memory of the control net the flags choose.
inline MlpMemory policy_memory(const PolicySettings& s) { return {s.policy == PolicyKind::Recurrent, s.history}; }

/// `init` with the memory weights' range the flags give.
inline InitConfig policy_init(InitConfig init, const PolicySettings& s) {
  init.memory_scale = s.memory_init;
  return init;
}

}  // namespace anv1::cli
