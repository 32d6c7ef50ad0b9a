#include "sim/trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace evo::sim {
namespace {

// Distinguishable colours for up to eight behaviours (cycled beyond).
constexpr std::array<const char*, 8> kBehaviourColours = {
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

const char* colour_of(int behaviour) {
  if (behaviour < 0) return "#000000";
  return kBehaviourColours[static_cast<std::size_t>(behaviour) % kBehaviourColours.size()];
}

}  // namespace

Trajectory::Trajectory(std::vector<std::string> behaviour_names,
                       std::vector<std::string> channel_names)
    : behaviour_names_(std::move(behaviour_names)), channel_names_(std::move(channel_names)) {}

void Trajectory::reserve(std::size_t samples) {
  time_.reserve(samples);
  pose_.reserve(samples);
  behaviour_.reserve(samples);
  channels_.reserve(samples * num_channels());
}

void Trajectory::add(double time, const Pose2& pose, int behaviour, const double* channels) {
  time_.push_back(time);
  pose_.push_back(pose);
  behaviour_.push_back(behaviour);
  channels_.insert(channels_.end(), channels, channels + num_channels());
}

void write_csv(const Trajectory& trajectory, std::ostream& out) {
  out << "time,x,y,heading,behaviour";
  for (const std::string& name : trajectory.channel_names()) out << ',' << name;
  out << '\n';
  const auto& names = trajectory.behaviour_names();
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const Pose2& pose = trajectory.pose(i);
    const int behaviour = trajectory.behaviour(i);
    out << trajectory.time(i) << ',' << pose.x << ',' << pose.y << ',' << pose.heading << ',';
    if (behaviour >= 0 && static_cast<std::size_t>(behaviour) < names.size()) {
      out << names[static_cast<std::size_t>(behaviour)];
    } else {
      out << behaviour;
    }
    for (std::size_t c = 0; c < trajectory.num_channels(); ++c) {
      out << ',' << trajectory.channel(i, c);
    }
    out << '\n';
  }
}

void write_svg(const ArenaModel& arena, const Trajectory& trajectory, std::ostream& out) {
  // Metres to pixels; y flips so that +y points up as in the arena file.
  constexpr double kScale = 100.0;
  constexpr double kMargin = 0.2;
  constexpr double kLegendHeight = 0.3;
  const Box2& b = arena.bounds;
  const double width = (b.max_x - b.min_x + 2 * kMargin) * kScale;
  const double height = (b.max_y - b.min_y + 2 * kMargin + kLegendHeight) * kScale;
  const auto px = [&](double x) { return (x - b.min_x + kMargin) * kScale; };
  const auto py = [&](double y) { return (b.max_y + kMargin - y) * kScale; };

  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\""
      << height << "\" viewBox=\"0 0 " << width << ' ' << height << "\">\n";
  out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const ChargingStation& station : arena.stations) {
    out << "<circle cx=\"" << px(station.x) << "\" cy=\"" << py(station.y) << "\" r=\""
        << station.radius * kScale << "\" fill=\"#c8f0c8\" stroke=\"#2ca02c\"/>\n";
  }
  for (const Wall& wall : arena.walls) {
    out << "<line x1=\"" << px(wall.x0) << "\" y1=\"" << py(wall.y0) << "\" x2=\""
        << px(wall.x1) << "\" y2=\"" << py(wall.y1) << "\" stroke=\"#444\" stroke-width=\""
        << wall.thickness * kScale << "\" stroke-linecap=\"square\"/>\n";
  }
  for (const Pillar& pillar : arena.pillars) {
    out << "<circle cx=\"" << px(pillar.x) << "\" cy=\"" << py(pillar.y) << "\" r=\""
        << pillar.radius * kScale << "\" fill=\"#888\"/>\n";
  }
  // The path: one polyline per run of samples with the same behaviour, joined end to start.
  std::size_t begin = 0;
  while (begin < trajectory.size()) {
    std::size_t end = begin;
    const int behaviour = trajectory.behaviour(begin);
    while (end + 1 < trajectory.size() && trajectory.behaviour(end + 1) == behaviour) ++end;
    const std::size_t last = std::min(end + 1, trajectory.size() - 1);
    out << "<polyline fill=\"none\" stroke-width=\"3\" stroke=\"" << colour_of(behaviour)
        << "\" points=\"";
    for (std::size_t i = begin; i <= last; ++i) {
      out << px(trajectory.pose(i).x) << ',' << py(trajectory.pose(i).y) << ' ';
    }
    out << "\"/>\n";
    begin = end + 1;
  }
  const Pose2& start = arena.start;
  out << "<line x1=\"" << px(start.x) << "\" y1=\"" << py(start.y) << "\" x2=\""
      << px(start.x + 0.3 * std::cos(start.heading)) << "\" y2=\""
      << py(start.y + 0.3 * std::sin(start.heading))
      << "\" stroke=\"black\" stroke-width=\"2\"/>\n";
  out << "<circle cx=\"" << px(start.x) << "\" cy=\"" << py(start.y)
      << "\" r=\"5\" fill=\"black\"/>\n";
  // Legend along the bottom.
  const auto& names = trajectory.behaviour_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double x = 10.0 + 120.0 * static_cast<double>(i);
    const double y = height - 12.0;
    out << "<rect x=\"" << x << "\" y=\"" << y - 10 << "\" width=\"14\" height=\"10\" fill=\""
        << colour_of(static_cast<int>(i)) << "\"/><text x=\"" << x + 18 << "\" y=\"" << y
        << "\" font-size=\"12\" font-family=\"sans-serif\">" << names[i] << "</text>\n";
  }
  out << "</svg>\n";
}

}  // namespace evo::sim
