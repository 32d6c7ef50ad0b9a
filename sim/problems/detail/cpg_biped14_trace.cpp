#include "sim/problems/detail/cpg_biped14_trace.hpp"

#include <algorithm>
#include <span>

#include "sim/time_plot.hpp"

namespace evo::sim::detail {

namespace cpg = algorithms::cpg;

void CpgBiped14Trace::add(const Biped14& robot, const CpgBiped14Controller& controller,
                          double forward) {
  const auto& a = robot.data().joint_angle();
  const auto dof = [&](int joint) {
    return static_cast<std::size_t>(dofs_.dof[static_cast<std::size_t>(joint)]);
  };
  const double knee = a[dof(cpg::kLeftKnee)];
  time_.push_back(robot.data().time());
  hip_.push_back(a[dof(cpg::kLeftHip1)]);
  knee_rate_.push_back(knee_.empty() ? 0.0 : (knee - knee_.back()) / time_step_);
  knee_.push_back(knee);
  ankle_.push_back(a[dof(cpg::kLeftAnkle)]);
  bias_.push_back(controller.bias());
  forward_.push_back(forward);
  time_scale_.push_back(controller.time_scale());
  network_.push_back(controller.network_index());
  left_contact_.push_back(controller.sensors().contact[0] ? 1 : 0);
  right_contact_.push_back(controller.sensors().contact[1] ? 1 : 0);
  hip_target_.push_back(controller.targets()[dof(cpg::kLeftHip1)]);
  knee_target_.push_back(controller.targets()[dof(cpg::kLeftKnee)]);
}

double CpgBiped14Trace::trailing_speed(std::size_t i) const {
  std::size_t k = i;
  while (k > 0 && time_[i] - time_[k - 1] <= 1.0) --k;
  const double dt = time_[i] - time_[k];
  return dt > 0.0 ? (forward_[i] - forward_[k]) / dt : 0.0;
}

void CpgBiped14Trace::write_files(const std::filesystem::path& dir, const std::string& stem,
                                  const cpg::GaitSchedule& schedule) const {
  std::vector<EventMarker> events;
  for (const cpg::GaitEvent& e : schedule.events())
    events.push_back({e.time, cpg::GaitSchedule::label(e)});
  const double t_end = time_.empty() ? 0.0 : time_.back();
  write_csv_file({{"t", time_},
                  {"left_hip1", hip_},
                  {"left_knee", knee_},
                  {"left_knee_rate", knee_rate_},
                  {"left_ankle", ankle_},
                  {"bias_scale", bias_},
                  {"left_contact", left_contact_},
                  {"right_contact", right_contact_},
                  {"left_hip1_command", hip_target_},
                  {"left_knee_command", knee_target_}},
                 dir / (stem + "_joints.csv"));
  TimeChart joints;
  joints.title = "left hip1, knee and ankle angles [rad] and the bias scale against t";
  joints.time = time_;
  joints.time_range = ValueRange{0.0, t_end};
  const ValueRange angles{-1.5, 1.5};
  joints.series = {{"hip1", "blue", hip_, angles},
                   {"knee", "red", knee_, angles},
                   {"ankle", "green", ankle_, angles},
                   {"bias scale", "grey", bias_, angles}};
  joints.markers = events;
  // The first rate is 0 by definition, not a sample of the portrait.
  const std::size_t from = std::min<std::size_t>(1, knee_.size());
  joints.panels = {{"left knee phase portrait: rate vs angle", "black",
                    std::span(knee_).subspan(from), std::span(knee_rate_).subspan(from),
                    std::nullopt, std::nullopt}};
  write_svg_file(joints, dir / (stem + "_joints.svg"));

  std::vector<double> speed(time_.size());
  for (std::size_t i = 0; i < speed.size(); ++i) speed[i] = trailing_speed(i);
  write_csv_file({{"t", time_},
                  {"x", forward_},
                  {"speed", speed},
                  {"bias_scale", bias_},
                  {"time_scale", time_scale_},
                  {"network", network_}},
                 dir / (stem + "_speed.csv"));
  double top = 0.5;
  for (const double v : speed) top = std::max(top, v);
  TimeChart chart;
  chart.title = "forward speed over the last second and the bias scale against t";
  chart.time = time_;
  chart.time_range = ValueRange{0.0, t_end};
  chart.series = {{"speed m/s", "blue", speed, ValueRange{0.0, top}},
                  {"bias scale", "grey", bias_, ValueRange{0.0, 2.0}}};
  chart.markers = std::move(events);
  write_svg_file(chart, dir / (stem + "_speed.svg"));
}

}  // namespace evo::sim::detail
