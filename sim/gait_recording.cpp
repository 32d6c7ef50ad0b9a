#include "sim/gait_recording.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "algorithms/contracts.hpp"

namespace evo::sim {
namespace {

Vec3 joint_anchor(const ArticulatedModel& model, const BipedData& data, int joint) {
  const dJointID ode = data.joint(joint);
  if (ode == nullptr) {  // welded: the anchor moves with the parent link
    const auto j = static_cast<std::size_t>(joint);
    return data.link_point(model.joint_parent[j], model.joint_anchor[j]);
  }
  dVector3 a;
  if (dJointGetType(ode) == dJointTypeHinge) {
    dJointGetHingeAnchor(ode, a);
  } else {
    dJointGetUniversalAnchor(ode, a);
  }
  return {a[0], a[1], a[2]};
}

std::string number(double value, int digits = 4) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

}  // namespace

GaitRecording::GaitRecording(double frame_interval) : frame_interval_(frame_interval) {
  EVO_DEMAND(frame_interval > 0.0);
}

void GaitRecording::reserve(std::size_t steps, double time_step, std::size_t joints) {
  time_.reserve(steps);
  head_height_.reserve(steps);
  for (auto& f : foot_) f.reserve(steps);
  torso_forward_.reserve(steps);
  torso_heading_.reserve(steps);
  energy_.reserve(steps);
  fitness_.reserve(steps);
  const auto frames = static_cast<std::size_t>(static_cast<double>(steps) * time_step / frame_interval_) + 2;
  frame_time_.reserve(frames);
  frame_bones_.reserve(frames);
  (void)joints;
}

void GaitRecording::add(const ArticulatedModel& model, const BipedData& data,
                        double fitness_so_far) {
  const double time = data.time() - clock_start_;
  time_.push_back(time);
  head_height_.push_back(data.head_height());
  foot_[0].push_back(data.foot_position(Side::kLeft));
  foot_[1].push_back(data.foot_position(Side::kRight));
  torso_forward_.push_back(forward_coordinate(model, data.link_position(model.torso_link)));
  torso_heading_.push_back(link_heading(model, data, model.torso_link));
  energy_.push_back(data.total_energy());
  fitness_.push_back(fitness_so_far);
  if (time + 1e-9 < next_frame_) return;
  next_frame_ += frame_interval_;
  std::vector<double> bones;
  bones.reserve(8 * model.num_joints());
  for (std::size_t j = 0; j < model.num_joints(); ++j) {
    const Vec3 anchor = joint_anchor(model, data, static_cast<int>(j));
    for (const int link : {model.joint_parent[j], model.joint_child[j]}) {
      const Vec3 centre = data.link_position(link);
      bones.push_back(forward_coordinate(model, centre));
      bones.push_back(centre[2]);
      bones.push_back(forward_coordinate(model, anchor));
      bones.push_back(anchor[2]);
    }
  }
  frame_time_.push_back(time);
  frame_bones_.push_back(std::move(bones));
}

double GaitRecording::torso_heading(std::size_t i) const {
  return heading_turn(torso_heading_.front(), torso_heading_[i]) * 180.0 / std::numbers::pi;
}

void write_csv(const GaitRecording& r, std::ostream& out) {
  out << "time,head_height,left_x,left_y,left_z,right_x,right_y,right_z,torso_forward,energy,"
         "fitness,torso_heading\n";
  char line[400];
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Vec3& l = r.foot_[0][i];
    const Vec3& rt = r.foot_[1][i];
    std::snprintf(line, sizeof line, "%.4f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.8g,%.4g\n",
                  r.time_[i], r.head_height_[i], l[0], l[1], l[2], rt[0], rt[1], rt[2],
                  r.torso_forward_[i], r.energy_[i], r.fitness_[i], r.torso_heading(i));
    out << line;
  }
}

void write_gait_svg(const GaitRecording& r, const std::string& title, std::ostream& out,
                    std::size_t max_frames) {
  // Which frames: evenly spaced over the recording.
  std::vector<std::size_t> frames;
  const std::size_t n = r.num_frames();
  const std::size_t shown = std::min(n, std::max<std::size_t>(1, max_frames));
  for (std::size_t k = 0; k < shown && n > 0; ++k) {
    frames.push_back(shown == 1 ? 0 : k * (n - 1) / (shown - 1));
  }
  // Figure size from the frames' bones.
  double height = 0.1;
  double half_width = 0.05;
  for (const std::size_t f : frames) {
    const auto& b = r.frame_bones(f);
    double centre = 0;
    for (std::size_t i = 0; i < b.size(); i += 2) centre += b[i];
    centre /= std::max<std::size_t>(1, b.size() / 2);
    for (std::size_t i = 0; i < b.size(); i += 2) {
      height = std::max(height, b[i + 1]);
      half_width = std::max(half_width, std::abs(b[i] - centre));
    }
  }
  const double cell_m = std::max(2.2 * half_width, 0.45 * height);  // metres per cell
  const double scale = 150.0 / height;                               // px per metre
  const double cell = std::max(cell_m * scale, 84.0);                // room for the labels
  const double left = 50, top = 40;
  const double strip_h = height * scale + 30;
  const double plot_top = top + strip_h + 40, plot_h = 160;
  const double width = std::max(1000.0, left + cell * static_cast<double>(std::max<std::size_t>(1, frames.size())) + 20);
  const double plot_w = width - left - 20;
  const double total_h = plot_top + plot_h + 50;

  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << number(width, 6) << "\" height=\""
      << number(total_h, 6) << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << left << "\" y=\"20\" font-size=\"13\">" << title << "</text>\n";
  const double ground = top + height * scale;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& b = r.frame_bones(frames[k]);
    double centre = 0;
    for (std::size_t i = 0; i < b.size(); i += 2) centre += b[i];
    centre /= std::max<std::size_t>(1, b.size() / 2);
    const double x0 = left + cell * (static_cast<double>(k) + 0.5);
    out << "<line x1=\"" << number(x0 - cell / 2 + 4, 6) << "\" y1=\"" << number(ground, 6) << "\" x2=\""
        << number(x0 + cell / 2 - 4, 6) << "\" y2=\"" << number(ground, 6) << "\" stroke=\"#999\"/>\n";
    out << "<path fill=\"none\" stroke=\"#222\" stroke-width=\"2\" stroke-linecap=\"round\" d=\"";
    for (std::size_t i = 0; i + 3 < b.size(); i += 4) {
      out << "M" << number(x0 + (b[i] - centre) * scale, 6) << " " << number(ground - b[i + 1] * scale, 6)
          << "L" << number(x0 + (b[i + 2] - centre) * scale, 6) << " "
          << number(ground - b[i + 3] * scale, 6);
    }
    out << "\"/>\n<text x=\"" << number(x0, 6) << "\" y=\"" << number(ground + 14, 6)
        << "\" text-anchor=\"middle\">" << number(r.frame_time(frames[k]), 4) << " s</text>\n"
        << "<text x=\"" << number(x0, 6) << "\" y=\"" << number(ground + 27, 6)
        << "\" text-anchor=\"middle\" fill=\"#555\">" << number(centre, 3) << " m</text>\n";
  }
  // Feet heights against time.
  double t_max = 1e-9, z_max = 1e-4;
  for (std::size_t i = 0; i < r.size(); ++i) {
    t_max = std::max(t_max, r.time(i));
    z_max = std::max({z_max, r.foot(Side::kLeft, i)[2], r.foot(Side::kRight, i)[2]});
  }
  const auto px = [&](double t) { return left + t / t_max * plot_w; };
  const auto py = [&](double z) { return plot_top + plot_h - z / z_max * plot_h; };
  out << "<rect x=\"" << left << "\" y=\"" << number(plot_top, 6) << "\" width=\"" << number(plot_w, 6)
      << "\" height=\"" << plot_h << "\" fill=\"none\" stroke=\"#888\"/>\n"
      << "<text x=\"" << left << "\" y=\"" << number(plot_top - 6, 6)
      << "\">feet heights h(t) (centre of mass of each foot), max " << number(z_max, 3)
      << " m</text>\n<text x=\"" << number(left + plot_w, 6) << "\" y=\"" << number(plot_top + plot_h + 16, 6)
      << "\" text-anchor=\"end\">" << number(t_max, 4) << " s</text>\n";
  const char* colours[2] = {"#1f77b4", "#d62728"};
  const char* names[2] = {"left", "right"};
  const std::size_t stride = std::max<std::size_t>(1, r.size() / 2000);
  for (int side = 0; side < 2; ++side) {
    out << "<polyline fill=\"none\" stroke=\"" << colours[side] << "\" stroke-width=\"1.2\" points=\"";
    for (std::size_t i = 0; i < r.size(); i += stride) {
      out << number(px(r.time(i)), 6) << "," << number(py(r.foot(static_cast<Side>(side), i)[2]), 6) << " ";
    }
    out << "\"/>\n<text x=\"" << number(left + 60.0 * side, 6) << "\" y=\"" << number(plot_top + plot_h + 16, 6)
        << "\" fill=\"" << colours[side] << "\">" << names[side] << "</text>\n";
  }
  out << "</svg>\n";
}

}  // namespace evo::sim
