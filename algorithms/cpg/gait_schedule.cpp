#include "algorithms/cpg/gait_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "algorithms/contracts.hpp"

namespace evo::algorithms::cpg {
namespace {

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

bool parse_number(const std::string& text, double& out) {
  std::istringstream in(text);
  in >> out;
  return !in.fail() && in.eof() && std::isfinite(out);
}

// "A,B[,C]" into numbers; false unless there are 2 or 3 of them, each finite.
bool parse_numbers(const std::string& text, std::vector<double>& out) {
  out.clear();
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) {
    double v = 0.0;
    if (!parse_number(item, v)) return false;
    out.push_back(v);
  }
  return !text.empty() && text.back() != ',' && (out.size() == 2 || out.size() == 3);
}

constexpr const char* kActions = " (bias=S, time=S, stop, go, switch, push=FX,FY[,S])";

}  // namespace

GaitSchedule::GaitSchedule(const GaitScheduleSettings& settings, std::vector<GaitEvent> events)
    : events_(std::move(events)) {
  EVO_DEMAND(settings.ramp > 0.0 && settings.switch_ramp > 0.0);
  EVO_DEMAND(std::is_sorted(events_.begin(), events_.end(),
                            [](const GaitEvent& a, const GaitEvent& b) { return a.time < b.time; }));
  keys_.push_back({0.0, settings.initial_bias});
  double level = settings.initial_bias;
  bool stopped = false;
  for (const GaitEvent& e : events_) {
    switch (e.kind) {
      case GaitEvent::Kind::kBias:
        level = e.value;
        if (!stopped) ramp_to(e.time, level, settings.ramp);
        break;
      case GaitEvent::Kind::kStop:
        stopped = true;
        ramp_to(e.time, 0.0, settings.ramp);
        break;
      case GaitEvent::Kind::kGo:
        stopped = false;
        ramp_to(e.time, level, settings.ramp);
        break;
      case GaitEvent::Kind::kSwitch: {
        const double low = std::min(value_at(e.time), settings.switch_bias * level);
        ramp_to(e.time, low, 0.0);
        if (!stopped) ramp_to(e.time, level, settings.switch_ramp);
        break;
      }
      case GaitEvent::Kind::kTimeScale:
      case GaitEvent::Kind::kPush:
        break;
    }
  }
}

double GaitSchedule::value_at(double t) const {
  // The last key at or before t, interpolated towards the next one.
  std::size_t i = 0;
  while (i + 1 < keys_.size() && keys_[i + 1].time <= t) ++i;
  if (i + 1 == keys_.size()) return keys_[i].value;
  const Key& a = keys_[i];
  const Key& b = keys_[i + 1];
  return a.value + (b.value - a.value) * (t - a.time) / (b.time - a.time);
}

void GaitSchedule::ramp_to(double time, double target, double seconds) {
  const double from = value_at(time);
  while (!keys_.empty() && keys_.back().time > time) keys_.pop_back();
  keys_.push_back({time, from});
  if (seconds > 0.0) {
    keys_.push_back({time + seconds, target});
  } else {
    keys_.push_back({time, target});
  }
}

double GaitSchedule::bias(double t) const { return value_at(t); }

bool GaitSchedule::has_switch() const {
  return std::any_of(events_.begin(), events_.end(),
                     [](const GaitEvent& e) { return e.kind == GaitEvent::Kind::kSwitch; });
}

std::string GaitSchedule::label(const GaitEvent& e) {
  std::ostringstream out;
  switch (e.kind) {
    case GaitEvent::Kind::kBias: out << "bias=" << e.value; break;
    case GaitEvent::Kind::kTimeScale: out << "time=" << e.value; break;
    case GaitEvent::Kind::kStop: out << "stop"; break;
    case GaitEvent::Kind::kGo: out << "go"; break;
    case GaitEvent::Kind::kSwitch: out << "switch"; break;
    case GaitEvent::Kind::kPush: out << "push=" << e.value << "," << e.lateral; break;
  }
  return out.str();
}

GaitSchedule GaitSchedule::parse(const std::string& text, const GaitScheduleSettings& settings,
                                 const std::string& field) {
  std::vector<GaitEvent> events;
  std::string normalised = text;
  std::replace(normalised.begin(), normalised.end(), '\n', ';');
  std::stringstream list(normalised);
  int number = 0;
  for (std::string item; std::getline(list, item, ';');) {
    item = trimmed(item);
    if (item.empty()) continue;
    ++number;
    auto fail = [&](const std::string& why) {
      throw InvalidInput(field + ": event " + std::to_string(number) + " ('" + item + "'): " + why);
    };
    std::istringstream words(item);
    std::string time_text, action, extra;
    words >> time_text >> action >> extra;
    GaitEvent e;
    if (!parse_number(time_text, e.time) || e.time < 0.0) fail("'" + time_text + "' is not a time >= 0 s");
    if (action.empty() || !extra.empty()) fail(std::string("expected 'T ACTION'") + kActions);
    if (!events.empty() && e.time < events.back().time) fail("times must not decrease");
    const auto eq = action.find('=');
    const std::string name = action.substr(0, eq);
    if (name == "push" && eq != std::string::npos) {
      std::vector<double> v;
      if (!parse_numbers(action.substr(eq + 1), v)) fail("push wants FX,FY or FX,FY,S (N, N, s)");
      e.kind = GaitEvent::Kind::kPush;
      e.value = v[0];
      e.lateral = v[1];
      e.seconds = v.size() == 3 ? v[2] : kDefaultPushSeconds;
      if (std::abs(e.value) > kMaxPushForce || std::abs(e.lateral) > kMaxPushForce) {
        fail("a push's force must be within 1000 N");
      }
      if (e.seconds <= 0.0 || e.seconds > kMaxPushSeconds) fail("a push must last (0, 10] s");
    } else if (eq != std::string::npos) {
      if (!parse_number(action.substr(eq + 1), e.value)) fail("'" + action.substr(eq + 1) + "' is not a number");
      if (name == "bias") {
        e.kind = GaitEvent::Kind::kBias;
        if (e.value < 0.0 || e.value > kMaxBias) fail("bias must be in [0, 2]");
      } else if (name == "time") {
        e.kind = GaitEvent::Kind::kTimeScale;
        if (e.value < kMinTimeScale || e.value > kMaxTimeScale) fail("time must be in [0.25, 4]");
      } else {
        fail("unknown action '" + name + "'" + kActions);
      }
    } else if (name == "stop") {
      e.kind = GaitEvent::Kind::kStop;
    } else if (name == "go") {
      e.kind = GaitEvent::Kind::kGo;
    } else if (name == "switch") {
      e.kind = GaitEvent::Kind::kSwitch;
    } else {
      fail("unknown action '" + name + "'" + kActions);
    }
    events.push_back(e);
  }
  return GaitSchedule(settings, std::move(events));
}

}  // namespace evo::algorithms::cpg
