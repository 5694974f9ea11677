#pragma once
/// \file The flags that choose a command's control net, written once: --policy (feedforward or
/// recurrent) and --history (past inputs the net sees besides the current one), their table rows, and
/// the one function that turns them into the net's memory (MlpMemory, anv1/evolve/mlp.hpp).

#include <stdexcept>
#include <string>

#include "anv1/evolve/mlp.hpp"
#include "enums.hpp"
#include "option_table.hpp"

namespace anv1::cli {

/// What the policy flags set; a command's options struct derives from it.
struct PolicySettings {
  PolicyKind policy = PolicyKind::Feedforward;
  int history = 0;  ///< past inputs besides the current one, 0..kMaxMlpHistory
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
  throw std::logic_error("policy_option: no policy option " + flag);
}

/// The memory of the control net the flags choose.
inline MlpMemory policy_memory(const PolicySettings& s) { return {s.policy == PolicyKind::Recurrent, s.history}; }

}  // namespace anv1::cli
