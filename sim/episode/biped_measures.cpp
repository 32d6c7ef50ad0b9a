#include "sim/episode/biped_measures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace evo::sim {

BipedEpisodeMeasures::BipedEpisodeMeasures(const ArticulatedModel& model, const BipedData& data,
                                           double min_swing_time)
    : model_(&model),
      time_step_(data.config().time_step),
      foot_start_{forward_coordinate(model, data.foot_position(Side::kLeft)),
                  forward_coordinate(model, data.foot_position(Side::kRight))},
      midpoint_start_(data.feet_midpoint()),
      heading_start_(link_heading(model, data, model.torso_link)),
      window_(std::lround(kProgressWindow / time_step_)),
      coast_(std::lround(kCoastWindow / time_step_), kCoastJointMotion, data.joint_angle(), data.feet_midpoint()),
      footsteps_(min_swing_time, 0.0),
      jitter_(data.joint_angle()) {}

double BipedEpisodeMeasures::displacement(const BipedData& data, Side side) const {
  return forward_coordinate(*model_, data.foot_position(side)) - foot_start_[static_cast<std::size_t>(side)];
}

double BipedEpisodeMeasures::feet_travel(const BipedData& data) const {
  return displacement(data, Side::kLeft) + displacement(data, Side::kRight);
}

void BipedEpisodeMeasures::after_step(const BipedData& data) {
  const double travel = feet_travel(data);
  progress_sum_ += travel;
  jitter_.update(data.joint_angle());
  coasted_ = coast_.update(data.joint_angle(), data.feet_midpoint());
  for (const Side side : {Side::kLeft, Side::kRight}) {
    footsteps_.update(side, data.foot_on_floor(side), forward_coordinate(*model_, data.foot_position(side)),
                      data.foot_position(side)[2], data.time());
  }
  window_.update(0.5 * travel);
}

double BipedEpisodeMeasures::swing_share(const BipedData& data) const {
  const double travel = feet_travel(data);
  return travel > 0.0 ? std::clamp(footsteps_.swing_travel() / travel, 0.0, 1.0) : 1.0;
}

double BipedEpisodeMeasures::heading_turn(const BipedData& data) const {
  return sim::heading_turn(heading_start_, link_heading(*model_, data, model_->torso_link));
}

void BipedEpisodeMeasures::write(const BipedData& data, double time, std::map<std::string, double>& m) const {
  const double distance = 0.5 * feet_travel(data);
  m["distance"] = distance;
  m["speed"] = time > 0.0 ? distance / time : 0.0;
  m["max_speed"] = window_.best() / std::min(kProgressWindow, std::max(time, time_step_));
  m["fell"] = data.fallen() ? 1.0 : 0.0;
  m["energy"] = data.total_energy();
  m["steps_left"] = footsteps_.steps(Side::kLeft);
  m["steps_right"] = footsteps_.steps(Side::kRight);
  m["jitter"] = jitter_.mean();
  m["swing_travel"] = footsteps_.swing_travel();
  m["coast_travel"] = coast_.travel();
  m["swing_share"] = swing_share(data);
  m["head_height"] = data.head_height();
  m["head_height_start"] = data.start_head_height();
  m["heading"] = heading_turn(data) * 180.0 / std::numbers::pi;
  const Vec3 mid = data.feet_midpoint();
  const Vec3& f = model_->forward;
  m["lateral"] = -f[1] * (mid[0] - midpoint_start_[0]) + f[0] * (mid[1] - midpoint_start_[1]);
}

bool biped_at_rest(const ArticulatedModel& model, const BipedData& data, double link_speed, double joint_rate) {
  for (const double rate : data.joint_rate()) {
    if (!(std::abs(rate) < joint_rate)) return false;  // NaN: not at rest
  }
  for (std::size_t l = 0; l < model.num_links(); ++l) {
    const Vec3 v = data.link_velocity(static_cast<int>(l));
    if (!(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) < link_speed)) return false;
  }
  return true;
}

}  // namespace evo::sim
