// The head's two speed-limited servos (see head_servos.hpp).
#include "head_servos.hpp"

#include <algorithm>
#include <cmath>

namespace anv1::head_detail {

HeadServos::HeadServos(const HeadModel::Impl& model, const ServoSettings& settings)
    : model_(model), settings_(settings) {
  yaw_.speed = pitch_.speed = settings_.max_speed;
}

double HeadServos::clamp_yaw(double y) const { return std::clamp(y, settings_.yaw_min, settings_.yaw_max); }
double HeadServos::clamp_pitch(double p) const { return std::clamp(p, settings_.pitch_min, settings_.pitch_max); }

void HeadServos::set_pose(mjData* d, double yaw, double pitch) {
  const HeadModel::Impl& M = model_;
  yaw = clamp_yaw(yaw);
  pitch = clamp_pitch(pitch);
  d->qpos[M.yaw_qpos] = yaw;
  d->qpos[M.pitch_qpos] = pitch;
  d->qvel[M.yaw_dof] = 0;
  d->qvel[M.pitch_dof] = 0;
  yaw_ = {yaw, yaw, yaw_.speed};
  pitch_ = {pitch, pitch, pitch_.speed};
  d->ctrl[M.yaw_act] = yaw;
  d->ctrl[M.pitch_act] = pitch;
}

void HeadServos::set_yaw_target(double rad, double fraction_max_speed) {
  yaw_.target = clamp_yaw(rad);
  yaw_.speed = fraction_max_speed * settings_.max_speed;
}

void HeadServos::set_pitch_target(double rad, double fraction_max_speed) {
  pitch_.target = clamp_pitch(rad);
  pitch_.speed = fraction_max_speed * settings_.max_speed;
}

void HeadServos::step(const mjModel* m, mjData* d) {
  const double dt = m->opt.timestep;
  for (Drive* j : {&yaw_, &pitch_}) {
    const double delta = j->target - j->setpoint, max = j->speed * dt;
    j->setpoint += std::clamp(delta, -max, max);
  }
  d->ctrl[model_.yaw_act] = yaw_.setpoint;
  d->ctrl[model_.pitch_act] = pitch_.setpoint;
  mj_step(m, d);
}

bool HeadServos::settled(const mjData* d) const {
  const HeadModel::Impl& M = model_;
  return std::fabs(yaw_.target - d->qpos[M.yaw_qpos]) <= settings_.settle_tolerance &&
         std::fabs(pitch_.target - d->qpos[M.pitch_qpos]) <= settings_.settle_tolerance &&
         std::fabs(d->qvel[M.yaw_dof]) <= settings_.settle_velocity &&
         std::fabs(d->qvel[M.pitch_dof]) <= settings_.settle_velocity && yaw_.setpoint == yaw_.target &&
         pitch_.setpoint == pitch_.target;
}

}  // namespace anv1::head_detail
