// Uses the installed head tasks without a world: the centering and tracking settings' checks and the
// paper's reward, all compiled into anv1::tasks.
#include <anv1/tasks/center_task.hpp>
#include <anv1/tasks/track_task.hpp>
#include <cstdio>
#include <exception>

int main() {
  anv1::CenterConfig center;
  center.perception = anv1::Perception::Oracle;
  center.validate();
  anv1::TrackConfig track;
  track.validate();
  bool refused = false;
  center.episodes = 0;  // outside 1..1000
  try {
    center.validate();
  } catch (const std::exception&) {
    refused = true;
  }
  const bool left = anv1::best_action(anv1::reward_center, anv1::Cell::Left) == anv1::HeadCommand::MoveLeft;
  std::printf("anv1::tasks alone: a %ld-parameter centering net, a %ld-parameter tracking net; episodes 0 %s; "
              "object on the left -> %s\n",
              static_cast<long>(center.shape().num_params()), static_cast<long>(track.shape().num_params()),
              refused ? "refused" : "accepted",
              anv1::head_command_name(anv1::best_action(anv1::reward_center, anv1::Cell::Left)));
  return refused && left ? 0 : 1;
}
