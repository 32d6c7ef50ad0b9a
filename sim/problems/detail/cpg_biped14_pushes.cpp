#include "sim/problems/detail/cpg_biped14_pushes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "algorithms/rng.hpp"
#include "sim/problems/detail/gait_walk.hpp"

namespace evo::sim::detail {

namespace cpg = algorithms::cpg;

CpgBiped14Pushes::CpgBiped14Pushes(const cpg::GaitSchedule& schedule,
                                   const RandomPushSettings& settings, const SupportConfig& support,
                                   std::uint64_t seed, std::size_t walk, int trial, double duration,
                                   const Vec3& fwd) {
  auto add = [&](double time, double ahead, double left, double seconds) {
    // The start frame (forward, left) in the world's.
    pushes_.push_back(
        {time, time + seconds, {ahead * fwd[0] - left * fwd[1], ahead * fwd[1] + left * fwd[0]}});
  };
  for (const cpg::GaitEvent& e : schedule.events()) {
    if (e.kind == cpg::GaitEvent::Kind::kPush) add(e.time, e.value, e.lateral, e.seconds);
  }
  if (settings.count > 0) {
    const std::uint64_t base =
        settings.seed >= 0 ? trial_seed(static_cast<std::uint64_t>(settings.seed), trial) : seed;
    algorithms::Rng rng(base ^ (0x5bd1e995ULL * (walk + 1)));
    const bool first_seconds =
        support.kind != SupportKind::kNone && support.duration == SupportDuration::kFirstSeconds;
    const double start = (first_seconds ? support.seconds : 0.0) + 1.0;
    for (int k = 0; k < settings.count; ++k) {
      const double time = rng.uniform(start, std::max(start, duration));
      const double angle = rng.uniform(0.0, 2.0 * std::numbers::pi);
      add(time, settings.force * std::cos(angle), settings.force * std::sin(angle),
          settings.seconds);
    }
  }
  std::stable_sort(pushes_.begin(), pushes_.end(),
                   [](const Push& a, const Push& b) { return a.time < b.time; });
}

void CpgBiped14Pushes::apply(Biped14& robot, int link, double now, double time_step) {
  while (next_ < pushes_.size() && pushes_[next_].time <= now) ++next_;
  if (next_ == 0) return;
  const Push& push = pushes_[next_ - 1];  // the latest begun
  if (now < push.until - 1e-9)
    robot.push(link, {push.force[0] * time_step, push.force[1] * time_step, 0.0});
}

}  // namespace evo::sim::detail
