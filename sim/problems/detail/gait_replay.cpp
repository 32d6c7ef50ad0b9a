#include "sim/problems/detail/gait_replay.hpp"

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "sim/time_plot.hpp"

namespace evo::sim::detail {
namespace {

constexpr const char* kTracedDofs[] = {"left_hip_pitch",  "left_knee",  "left_ankle_pitch",
                                       "right_hip_pitch", "right_knee", "right_ankle_pitch"};
constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c",
                                    "#9467bd", "#ff7f0e", "#17becf"};

}  // namespace

GaitJointTrace::GaitJointTrace(const ArticulatedModel& model, const ServoMapping& /*mapping*/) {
  for (const char* name : kTracedDofs) {
    const int dof = model.find_dof(name);
    if (dof < 0) continue;
    names_.emplace_back(name);
    dofs_.push_back(dof);
  }
  angle_.resize(names_.size());
}

void GaitJointTrace::add(const BipedData& data, std::span<const double> /*set_values*/) {
  time_.push_back(data.time());
  for (std::size_t k = 0; k < dofs_.size(); ++k) {
    angle_[k].push_back(data.joint_angle()[static_cast<std::size_t>(dofs_[k])]);
  }
}

void write_gait_extras(const std::filesystem::path& out_dir, const std::string& stem,
                       const proto::GaitGenome& gait, const GaitJointTrace& trace,
                       const std::string& title) {
  std::filesystem::create_directories(out_dir);
  // The states table: state (1, 2, ...), every state's set values phi1.., its ramp R (a
  // state shorter than the first one's shows nan for the set values it lacks).
  const int servos = gait.states_size() > 0 ? gait.states(0).angles_size() : 0;
  std::vector<std::vector<double>> table(static_cast<std::size_t>(servos) + 2);
  for (int i = 0; i < gait.states_size(); ++i) {
    table.front().push_back(i + 1);
    const auto& angles = gait.states(i).angles();
    for (int j = 0; j < servos; ++j) {
      table[static_cast<std::size_t>(j) + 1].push_back(j < angles.size() ? angles[j] : std::nan(""));
    }
    table.back().push_back(gait.states(i).ramp());
  }
  std::vector<CsvColumn> columns{{"state", table.front()}};
  for (int j = 0; j < servos; ++j) columns.push_back({"phi" + std::to_string(j + 1), table[static_cast<std::size_t>(j) + 1]});
  columns.push_back({"R", table.back()});
  write_csv_file(columns, out_dir / (stem + "_states.csv"));
  TimeChart chart;
  chart.title = title;
  chart.time = trace.time();
  chart.stacked = true;
  chart.plot_width = 800;
  chart.plot_height = 240;
  chart.placement = PanelPlacement::kBelow;
  chart.panel_width = 200;
  chart.panel_height = 280;
  for (std::size_t k = 0; k < trace.names().size(); ++k) {
    chart.series.push_back({trace.names()[k], kColours[k % 6], trace.angle()[k], std::nullopt});
  }
  // Phase portraits: angle (x) against angular velocity (y) of knees and ankles.
  std::vector<std::vector<double>> velocities;  // reserved: the panels' spans stay valid
  velocities.reserve(trace.names().size());
  for (std::size_t k = 0; k < trace.names().size(); ++k) {
    const std::string& name = trace.names()[k];
    if (name.find("knee") == std::string::npos && name.find("ankle") == std::string::npos) continue;
    const auto& a = trace.angle()[k];
    std::vector<double>& velocity = velocities.emplace_back(a.size(), 0.0);
    for (std::size_t i = 1; i < a.size(); ++i) {
      const double dt = trace.time()[i] - trace.time()[i - 1];
      velocity[i] = dt > 0 ? (a[i] - a[i - 1]) / dt : 0.0;
    }
    chart.panels.push_back({name + ": angle vs angular velocity", kColours[k % 6], a, velocity, std::nullopt,
                            std::nullopt});
  }
  write_svg_file(chart, out_dir / (stem + "_joints.svg"));
}

}  // namespace evo::sim::detail
