#pragma once
// Small ODE helpers the BipedData stages share (sim/robots/biped.cpp builds, biped_step.cpp
// steps, biped_sensors.cpp reads): 3-vectors and the actuation torques of a joint.

#include <ode/ode.h>

#include <cstddef>

#include "sim/robots/articulated_model.hpp"

namespace evo::sim::detail {

inline Vec3 to_vec3(const dReal* v) { return {v[0], v[1], v[2]}; }

inline Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// The actuation torques of an ODE joint about its axes (1 for a hinge, 2 for a universal
// joint) from its solved force `feedback`: the torque on the parent body minus the moment of
// the constraint force about the parent's centre of mass. Returns the number of axes.
inline std::size_t actuation_torques(bool hinge, dJointID joint, dBodyID parent,
                                     const dJointFeedback& feedback, double torques[2]) {
  dVector3 anchor;
  dVector3 axes[2];
  if (hinge) {
    dJointGetHingeAnchor(joint, anchor);
    dJointGetHingeAxis(joint, axes[0]);
  } else {
    dJointGetUniversalAnchor(joint, anchor);
    dJointGetUniversalAxis1(joint, axes[0]);
    dJointGetUniversalAxis2(joint, axes[1]);
  }
  const Vec3 lever = minus(to_vec3(anchor), to_vec3(dBodyGetPosition(parent)));
  const Vec3 torque = minus(to_vec3(feedback.t1), cross(lever, to_vec3(feedback.f1)));
  const std::size_t count = hinge ? 1 : 2;
  for (std::size_t a = 0; a < count; ++a) torques[a] = dot(torque, to_vec3(axes[a]));
  return count;
}

}  // namespace evo::sim::detail
