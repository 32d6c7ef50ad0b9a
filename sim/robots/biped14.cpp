#include "sim/robots/biped14.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>


#include "algorithms/contracts.hpp"

namespace evo::sim {
namespace {

// ODE category bits: robot parts and support ends never collide with each other; both
// collide with the floor (category and collide bits all ones).
constexpr unsigned long kPartCategory = 4;
constexpr unsigned long kSupportCategory = 2;

int required_link(const ArticulatedModel& model, const std::string& name) {
  const int link = model.find_link(name);
  if (link < 0) throw InvalidInput(model.source + ": biped14 needs a link called " + name);
  return link;
}

}  // namespace

WorldConfig biped14_world_config() { return biped_world_config(0.005, StepMethod::kQuick, 20); }

Biped14::Biped14(const ArticulatedModel& model, const WorldConfig& config, const BipedOptions& options,
                 const SupportConfig& support, std::uint64_t seed)
    : model_(&model), support_(support), data_(model, config, options, seed) {
  pelvis_ = required_link(model, "pelvis");
  torso_ = required_link(model, "torso");
  thigh_ = {required_link(model, "left_thigh"), required_link(model, "right_thigh")};
  shank_ = {required_link(model, "left_shank"), required_link(model, "right_shank")};
  locked_.assign(model.num_dofs(), 0);
  targets_.assign(model.num_dofs(), 0.0);
  set_servo_targets(model, data_, targets_);
  for (const int dof : options.welded_dofs) locked_[static_cast<std::size_t>(dof)] = 1;
  for (std::size_t b = 0; b < data_.num_bodies(); ++b) {
    for (dGeomID g = dBodyGetFirstGeom(data_.body_at(b)); g != nullptr; g = dBodyGetNextGeom(g)) {
      dGeomSetCategoryBits(g, kPartCategory);
      dGeomSetCollideBits(g, ~kSupportCategory);
    }
  }
  if (support.kind == SupportKind::kNone) return;
  const dBodyID pelvis = data_.body(pelvis_);
  const dReal* p = dBodyGetPosition(pelvis);
  const double d = support.distance;
  std::vector<std::array<double, 2>> ends = {{0.0, d}, {0.0, -d}};
  if (support.kind == SupportKind::kFourPoint) {
    ends.push_back({d, 0.0});
    ends.push_back({-d, 0.0});
  }
  for (const auto& e : ends) {
    const dGeomID g = dCreateSphere(data_.world().space(), kSupportEndRadius);
    dGeomSetBody(g, pelvis);
    // In the start pose every link has the world's orientation: body offsets are world offsets.
    dGeomSetOffsetPosition(g, e[0], e[1], support.height + kSupportEndRadius - p[2]);
    dGeomSetCategoryBits(g, kSupportCategory);
    dGeomSetCollideBits(g, 1);
    ends_.push_back(g);
  }
  support_active_ = true;
}

void Biped14::set_locked(int dof, bool locked) {
  EVO_DEMAND(dof >= 0 && static_cast<std::size_t>(dof) < locked_.size());
  EVO_DEMAND(locked || !data_.welded(dof));  // a weld is for the whole run
  locked_[static_cast<std::size_t>(dof)] = locked ? 1 : 0;
  if (locked) {
    targets_[static_cast<std::size_t>(dof)] = 0.0;
    set_servo_targets(*model_, data_, targets_);
  }
}

void Biped14::set_targets(std::span<const double> targets) {
  EVO_DEMAND(targets.size() == targets_.size());
  for (std::size_t i = 0; i < targets_.size(); ++i) targets_[i] = locked_[i] != 0 ? 0.0 : targets[i];
  set_servo_targets(*model_, data_, targets_);
}

void Biped14::set_torques(std::span<const double> torques) {
  EVO_DEMAND(torques.size() == targets_.size());
  for (std::size_t i = 0; i < targets_.size(); ++i) {
    targets_[i] = locked_[i] != 0 ? std::numeric_limits<double>::quiet_NaN() : torques[i];
  }
  set_joint_torques(*model_, data_, targets_);
}

void Biped14::drop_support() {
  for (const dGeomID g : ends_) dGeomDisable(g);
  support_active_ = false;
  dropped_at_ = data_.time();
}

StepStatus Biped14::step() {
  if (support_active_) {
    if (support_.duration == SupportDuration::kFirstSeconds && data_.time() >= support_.seconds - 1e-9) {
      drop_support();
    } else if (support_.duration == SupportDuration::kUntilHipBelow && hip_height() < support_.hip_threshold) {
      drop_support();
    }
  }
  return step_biped(*model_, data_);
}

bool Biped14::support_touching() const {
  if (!support_active_) return false;
  const double reach = kSupportEndRadius + data_.options().fall_contact_height;
  return std::any_of(ends_.begin(), ends_.end(), [&](dGeomID g) { return dGeomGetPosition(g)[2] < reach; });
}

double Biped14::hip_height() const { return data_.link_position(pelvis_)[2]; }

double Biped14::link_pitch(int link) const {
  const dReal* r = data_.link_rotation(link);
  // The link's z axis in world coordinates is the third column of R (row-major 3x4).
  const Vec3 up{r[2], r[6], r[10]};
  const Vec3& f = model_->forward;
  const double forward = up[0] * f[0] + up[1] * f[1] + up[2] * f[2];
  return std::atan2(forward, up[2]);
}

}  // namespace evo::sim
