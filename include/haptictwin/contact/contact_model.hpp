// Everything an engine needs to make the twin touch its scene: the twin's collision shapes, the
// obstacles and the contact law. Immutable once built; shared by engines like RobotModel.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "haptictwin/contact/collision_shape.hpp"
#include "haptictwin/contact/contact_parameters.hpp"
#include "haptictwin/contact/scene.hpp"

namespace haptictwin {

struct ContactModel {
  /// The twin's shapes (body -1 .. n-1); only those on moving bodies touch the scene.
  std::vector<CollisionShape> twin_shapes;
  Scene scene;
  ContactParameters params;
};

/// The contact at the engine's current state (after the last step or setState). All zero without
/// a ContactModel.
struct ContactReport {
  int count = 0;                   ///< contacts producing force (twin shape, obstacle pairs)
  double max_penetration_m = 0.0;  ///< deepest penetration of any contact (m)
  double normal_force_N = 0.0;     ///< sum of the springs' normal force magnitudes (N)
  /// Bit b + 1 set: body b (-1 the base's own shapes, 0..n-1 the moving bodies) is in contact.
  /// The scene's obstacles set no bit: they are not the twin's.
  std::uint32_t bodies_in_contact = 0;
};

}  // namespace haptictwin
