// The names of the centring rewards (center_task.hpp), apart from the task so that a reader of
// schedule files (and its fuzz target) needs only these.
#include <stdexcept>
#include <string>

#include "anv1/tasks/center_task.hpp"

namespace anv1 {

Reward parse_reward(const std::string& s) {
  if (s == "center") return Reward::Center;
  if (s == "left-third") return Reward::LeftThird;
  throw std::invalid_argument("reward must be center or left-third, got '" + s + "'");
}
const char* reward_name(Reward r) {
  switch (r) {
    case Reward::Center: return "center";
    case Reward::LeftThird: return "left-third";
  }
  return "?";
}

}  // namespace anv1
