// The Panda at its home pose with its tool on a table (test::tableScene), shown in the views
// with a scene, while the state says the last body is in contact: for the views' contact tests
// (tests/view_contact_test.sh) and docs/img/contact_views_*.png. No physics: the poses and the
// contact bits are set here, so the views are tested apart from the engine.
// Usage: view_contact_demo [--serve ADDR:PORT] [--web-dir DIR] [--visualize] [--seconds S]
//                          [--period S]
// --period P: the last body is in contact for P s, then free for P s, and so on (0: always in
// contact, the default). Prints "browser view: URL" with --serve; runs --seconds (default 30).
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>
#include <thread>

#include "haptictwin/io/pose_columns.hpp"
#include "haptictwin/visual/twin_viewer.hpp"
#include "haptictwin/visual/view_state.hpp"
#include "view_scene_support.hpp"

using namespace haptictwin;

int main(int argc, char** argv) {
  ViewerOptions options;
  options.title = "HapticTwin: contact";
  double seconds = 30.0, period = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--serve") {
      options.serve = value();
    } else if (a == "--web-dir") {
      options.web_dir = value();
    } else if (a == "--visualize") {
      options.desktop = true;
    } else if (a == "--seconds") {
      seconds = std::stod(value());
    } else if (a == "--period") {
      period = std::stod(value());
    } else {
      std::cerr << "unknown option " << a << "\n";
      return 2;
    }
  }
  try {
    test::ModelWithVisuals panda = test::loadWithVisuals("panda");
    const Eigen::VectorXd q = getHomeConfiguration(getBuiltinModel("panda"), panda.model);
    const int last = panda.model.getNumJoints() - 1;
    // The table's top touches the lowest point of the last body's visuals, 2 mm deep.
    const std::vector<Eigen::Isometry3d> X_RC = panda.model.calcBodyPoses(q);
    double low_z = std::numeric_limits<double>::infinity();
    for (const VisualMesh& m : panda.visuals.meshes) {
      if (m.body != last) continue;
      for (const Eigen::Vector3f& p : m.positions) {
        low_z =
            std::min(low_z, (X_RC[static_cast<std::size_t>(last)] * m.X_BV * p.cast<double>()).z());
      }
    }
    const Eigen::Isometry3d X_RE = panda.model.calcX_RE(q);
    const Scene scene = test::tableScene(X_RE.translation().x(), low_z + 0.002);
    auto model = std::make_shared<const RobotModel>(std::move(panda.model));
    TwinViewer viewer(model, panda.visuals, options, &scene);
    if (!viewer.getUrl().empty()) std::cout << "browser view: " << viewer.getUrl() << std::endl;
    ViewState view;
    view.num_joints = model->getNumJoints();
    for (int i = 0; i < view.num_joints; ++i) view.q[static_cast<std::size_t>(i)] = q[i];
    storePose(X_RE, view.X_RE.data());
    const auto start = std::chrono::steady_clock::now();
    for (int frame = 0;; ++frame) {
      const double t = 0.02 * frame;
      if (t > seconds) break;
      const bool touching = period <= 0.0 || std::fmod(t, 2.0 * period) < period;
      view.t_s = t;
      view.bodies_in_contact = touching ? 1u << (last + 1) : 0u;
      viewer.publish(view);
      std::this_thread::sleep_until(start + std::chrono::milliseconds(20 * (frame + 1)));
    }
    viewer.stop();
  } catch (const std::exception& e) {
    std::cerr << "view_contact_demo: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
