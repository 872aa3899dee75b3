// Scenes made in code for the views' tests (tests/test_view_contact.cpp and the view_contact_demo
// that the browser and desktop contact tests drive): a box as the triangle mesh a Scene carries
// in Scene::visuals, and the Panda's visuals with a table under its tool.
#pragma once

#include <string>

#include "haptictwin/contact/scene.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/model/urdf_loader.hpp"
#include "haptictwin/visual/visual_model.hpp"
#include "test_support.hpp"

namespace haptictwin::test {

/// A box of full edge lengths `size` (m) centred on its frame V, placed at X_RV in R: 24
/// vertices (4 per face, each face its own normal), 12 triangles counter-clockwise from outside.
inline VisualMesh boxVisual(const std::string& link, const Eigen::Vector3d& size,
                            const Eigen::Isometry3d& X_RV, const Eigen::Vector4f& rgba) {
  VisualMesh v;
  v.link = link;
  v.body = -1;
  v.X_BV = X_RV;
  v.rgba = rgba;
  v.source = "box";
  const Eigen::Vector3f h = (0.5 * size).cast<float>();
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = static_cast<float>(sign);
      // u, v span the face so that u x v = n (counter-clockwise seen from outside).
      Eigen::Vector3f u = Eigen::Vector3f::Zero();
      u[(axis + 1) % 3] = 1.0f;
      const Eigen::Vector3f w = n.cross(u);
      const auto first = static_cast<std::uint32_t>(v.positions.size());
      for (const auto& c : {Eigen::Vector2f(-1, -1), Eigen::Vector2f(1, -1), Eigen::Vector2f(1, 1),
                            Eigen::Vector2f(-1, 1)}) {
        v.positions.push_back((n + c[0] * u + c[1] * w).cwiseProduct(h));
        v.normals.push_back(n);
      }
      for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) v.indices.push_back(first + k);
    }
  }
  return v;
}

/// A table of 0.6 x 0.8 m whose top (0.04 m thick) is at height `top_z_m` in R, from x_m - 0.1
/// to x_m + 0.5 (so it stays clear of a base at the origin), on four legs down to z = 0, wood
/// brown, and a grey fixture block on it beside x_m: visuals "table" (5) and "fixture" (1).
inline Scene tableScene(double x_m, double top_z_m) {
  Scene scene;
  scene.source = "table (made in code)";
  scene.sha256 = std::string(64, '0');
  const Eigen::Vector4f wood(0.55f, 0.38f, 0.22f, 1.0f);
  const double cx = x_m + 0.2;
  Eigen::Isometry3d X_RT = Eigen::Isometry3d::Identity();
  X_RT.translation() = Eigen::Vector3d(cx, 0.0, top_z_m - 0.02);
  scene.visuals.push_back(boxVisual("table", Eigen::Vector3d(0.6, 0.8, 0.04), X_RT, wood));
  const double leg = top_z_m - 0.04;
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      Eigen::Isometry3d X_RL = Eigen::Isometry3d::Identity();
      X_RL.translation() = Eigen::Vector3d(cx + sx * 0.26, sy * 0.36, 0.5 * leg);
      scene.visuals.push_back(boxVisual("table", Eigen::Vector3d(0.04, 0.04, leg), X_RL, wood));
    }
  }
  Eigen::Isometry3d X_RF = Eigen::Isometry3d::Identity();
  X_RF.translation() = Eigen::Vector3d(x_m + 0.1, 0.25, top_z_m + 0.05);
  X_RF.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  scene.visuals.push_back(boxVisual("fixture", Eigen::Vector3d(0.1, 0.15, 0.1), X_RF,
                                    Eigen::Vector4f(0.35f, 0.4f, 0.45f, 1.0f)));
  return scene;
}

/// The built-in model `name` with its visuals, as the apps load them.
struct ModelWithVisuals {
  RobotModel model;
  VisualModel visuals;
};
inline ModelWithVisuals loadWithVisuals(const std::string& name) {
  RobotModel model = loadRobotModel(modelPath(name), getBuiltinModel(name).chain);
  VisualModel visuals = loadVisualModel(model, readFile(modelPath(name)), {modelsDir(), {}});
  return {std::move(model), std::move(visuals)};
}

}  // namespace haptictwin::test
