#include "sim/problems/detail/gait_replay.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace evo::sim::detail {
namespace {

constexpr const char* kTracedDofs[] = {"left_hip_pitch",  "left_knee",  "left_ankle_pitch",
                                       "right_hip_pitch", "right_knee", "right_ankle_pitch"};
constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c",
                                    "#9467bd", "#ff7f0e", "#17becf"};

std::ofstream open_file(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return out;
}

// A polyline of (x, y) pairs mapped into the box [x0, x0 + w] x [y0, y0 + h].
void polyline(std::ostream& out, const std::vector<double>& xs, const std::vector<double>& ys,
              double x0, double y0, double w, double h, const char* colour) {
  if (xs.empty()) return;
  const auto [xmin_it, xmax_it] = std::minmax_element(xs.begin(), xs.end());
  const auto [ymin_it, ymax_it] = std::minmax_element(ys.begin(), ys.end());
  const double xspan = std::max(*xmax_it - *xmin_it, 1e-9);
  const double yspan = std::max(*ymax_it - *ymin_it, 1e-9);
  out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1\" points=\"";
  const std::size_t stride = std::max<std::size_t>(1, xs.size() / 2000);
  for (std::size_t i = 0; i < xs.size(); i += stride) {
    out << x0 + w * (xs[i] - *xmin_it) / xspan << ',' << y0 + h - h * (ys[i] - *ymin_it) / yspan
        << ' ';
  }
  out << "\"/>\n";
}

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
  {
    std::ofstream out = open_file(out_dir / (stem + "_states.csv"));
    out << "state";
    const int servos = gait.states_size() > 0 ? gait.states(0).angles_size() : 0;
    for (int j = 0; j < servos; ++j) out << ",phi" << j + 1;
    out << ",R\n";
    for (int i = 0; i < gait.states_size(); ++i) {
      out << i + 1;
      for (const int value : gait.states(i).angles()) out << ',' << value;
      out << ',' << gait.states(i).ramp() << '\n';
    }
  }
  std::ofstream out = open_file(out_dir / (stem + "_joints.svg"));
  constexpr double kWidth = 900;
  constexpr double kHeight = 620;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\""
      << kHeight << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"10\" y=\"18\" font-size=\"13\">" << title << "</text>\n"
      << "<text x=\"10\" y=\"40\" font-size=\"11\">joint angles (rad, each curve scaled to "
         "its range) against time (s)</text>\n";
  const double degrees = 180.0 / std::numbers::pi;
  for (std::size_t k = 0; k < trace.names().size(); ++k) {
    const auto& a = trace.angle()[k];
    const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
    polyline(out, trace.time(), a, 60, 50 + 40.0 * static_cast<double>(k), 820, 36, kColours[k % 6]);
    out << "<text x=\"2\" y=\"" << 72 + 40 * k << "\" font-size=\"9\" fill=\"" << kColours[k % 6]
        << "\">" << trace.names()[k].substr(0, 10) << "</text>\n";
    if (!a.empty()) {
      out << "<text x=\"884\" y=\"" << 72 + 40 * k << "\" font-size=\"8\">" << std::lround(*lo * degrees)
          << ".." << std::lround(*hi * degrees) << "</text>\n";
    }
  }
  // Phase portraits: angle (x) against angular velocity (y) of knees and ankles.
  int panel = 0;
  for (std::size_t k = 0; k < trace.names().size(); ++k) {
    const std::string& name = trace.names()[k];
    if (name.find("knee") == std::string::npos && name.find("ankle") == std::string::npos) continue;
    const auto& a = trace.angle()[k];
    std::vector<double> velocity(a.size(), 0.0);
    for (std::size_t i = 1; i < a.size(); ++i) {
      const double dt = trace.time()[i] - trace.time()[i - 1];
      velocity[i] = dt > 0 ? (a[i] - a[i - 1]) / dt : 0.0;
    }
    const double x0 = 20 + 220.0 * panel;
    out << "<rect x=\"" << x0 << "\" y=\"300\" width=\"200\" height=\"280\" fill=\"none\" "
        << "stroke=\"#999\"/>\n<text x=\"" << x0 << "\" y=\"296\" font-size=\"10\">" << name
        << ": angle vs angular velocity</text>\n";
    polyline(out, a, velocity, x0 + 5, 305, 190, 270, kColours[k % 6]);
    ++panel;
  }
  out << "</svg>\n";
  if (!out) throw std::runtime_error("cannot write " + (out_dir / (stem + "_joints.svg")).string());
}

}  // namespace evo::sim::detail
