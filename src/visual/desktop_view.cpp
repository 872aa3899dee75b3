#include "haptictwin/visual/desktop_view.hpp"

#include <Simbody.h>

#include <signal.h>
#include <unistd.h>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "../engine/simbody_conversions.hpp"
#include "haptictwin/contact/scene.hpp"

namespace haptictwin {
namespace {

using detail::toTransform;

SimTK::PolygonalMesh toPolygonalMesh(const VisualMesh& v) {
  SimTK::PolygonalMesh mesh;
  for (const Eigen::Vector3f& p : v.positions) mesh.addVertex(SimTK::Vec3(p.x(), p.y(), p.z()));
  SimTK::Array_<int> face(3);
  for (std::size_t k = 0; k + 2 < v.indices.size(); k += 3) {
    for (int j = 0; j < 3; ++j)
      face[j] = static_cast<int>(v.indices[k + static_cast<std::size_t>(j)]);
    mesh.addFace(face);
  }
  return mesh;
}

// Generates every decoration each frame, so colours can follow the limit states.
class TwinDecorations : public SimTK::DecorationGenerator {
 public:
  struct Piece {
    SimTK::PolygonalMesh mesh;
    SimTK::Transform X_BV;
    SimTK::Vec3 colour;
    double opacity = 1.0;
    int body = -1;       ///< -1: the fixed base R (Ground)
    bool scene = false;  ///< a scene visual: on Ground, never recoloured
  };

  TwinDecorations(std::vector<Piece> pieces, std::vector<SimTK::MobilizedBodyIndex> bodies)
      : pieces_(std::move(pieces)), bodies_(std::move(bodies)) {}

  void setView(const ViewState& view) {
    std::lock_guard<std::mutex> lock(mutex_);
    view_ = view;
  }

  void generateDecorations(const SimTK::State&,
                           SimTK::Array_<SimTK::DecorativeGeometry>& geometry) override {
    ViewState view;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      view = view_;
    }
    for (const Piece& p : pieces_) {
      SimTK::DecorativeMesh d(p.mesh);
      d.setTransform(p.X_BV);
      d.setBodyId(p.body < 0 ? 0 : static_cast<int>(bodies_[static_cast<std::size_t>(p.body)]));
      // A body after joint i is red while joint i sits at a limit, magenta while it touches
      // something (bit body + 1 of bodies_in_contact).
      const bool at_limit = p.body >= 0 && p.body < view.num_joints &&
                            view.limit[static_cast<std::size_t>(p.body)] != 0;
      const bool in_contact =
          !p.scene && p.body + 1 < 32 && (view.bodies_in_contact >> (p.body + 1) & 1u) != 0;
      d.setColor(in_contact ? SimTK::Vec3(kContactColour[0], kContactColour[1], kContactColour[2])
                 : at_limit ? SimTK::Vec3(0.9, 0.1, 0.1)
                            : p.colour);
      d.setOpacity(p.opacity);
      geometry.push_back(d);
    }
    // The force at E, green: 1 cm per N, drawn from E along f; hidden below 0.5 N.
    const SimTK::Vec3 p_E(view.X_RE[0], view.X_RE[1], view.X_RE[2]);
    const SimTK::Vec3 f(view.wrench_E_R[0], view.wrench_E_R[1], view.wrench_E_R[2]);
    if (f.norm() > 0.5) {
      const double length = 0.01 * std::min(f.norm(), 100.0);
      const SimTK::Vec3 dir = SimTK::Vec3(SimTK::UnitVec3(f));
      const SimTK::Vec3 green(0.1, 0.75, 0.1);
      const SimTK::Vec3 tip = p_E + length * dir;
      SimTK::DecorativeLine shaft(p_E, tip);
      shaft.setColor(green).setLineThickness(5);
      geometry.push_back(shaft);
      // The head: four short lines back from the tip, 25 degrees off the shaft (the
      // visualizer draws lines reliably; its cones are not drawn everywhere).
      const SimTK::Vec3 side1 = SimTK::Vec3(SimTK::UnitVec3(f).perp());
      const SimTK::Vec3 side2 = SimTK::cross(dir, side1);
      const double head = std::min(0.05, 0.4 * length);
      const SimTK::Vec3 sides[4] = {side1, -side1, side2, -side2};
      for (const SimTK::Vec3& side : sides) {
        SimTK::DecorativeLine barb(tip,
                                   tip - head * (dir * std::cos(0.44) + side * std::sin(0.44)));
        barb.setColor(green).setLineThickness(5);
        geometry.push_back(barb);
      }
    }
    char text[64];
    std::snprintf(text, sizeof(text), "t = %.2f s  %s", view.t_s, view.state);
    SimTK::DecorativeText label(text);
    label.setIsScreenText(true);
    geometry.push_back(label);
  }

 private:
  std::vector<Piece> pieces_;
  std::vector<SimTK::MobilizedBodyIndex> bodies_;
  std::mutex mutex_;
  ViewState view_;
};

}  // namespace

struct DesktopView::Impl {
  const RobotModel& model;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  std::vector<SimTK::MobilizedBody::Free> bodies;
  TwinDecorations* decorations = nullptr;  // owned by the visualizer
  std::unique_ptr<SimTK::Visualizer> viz;
  SimTK::State state;

  explicit Impl(const RobotModel& m) : model(m) {}
};

DesktopView::DesktopView(const RobotModel& model, const VisualModel& visuals,
                         const std::string& title, const Scene* scene)
    : impl_(std::make_unique<Impl>(model)) {
  Impl& v = *impl_;
  const SimTK::Body::Rigid body(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::UnitInertia(1)));
  std::vector<SimTK::MobilizedBodyIndex> indices;
  for (int i = 0; i < model.getNumJoints(); ++i) {
    v.bodies.emplace_back(v.matter.Ground(), body);
    indices.push_back(v.bodies.back().getMobilizedBodyIndex());
  }
  std::vector<TwinDecorations::Piece> pieces;
  const auto add = [&pieces](const VisualMesh& m, bool in_scene) {
    TwinDecorations::Piece p;
    p.mesh = toPolygonalMesh(m);
    p.X_BV = toTransform(m.X_BV);
    p.colour = SimTK::Vec3(m.rgba[0], m.rgba[1], m.rgba[2]);
    p.opacity = m.rgba[3];
    p.body = in_scene ? -1 : m.body;
    p.scene = in_scene;
    pieces.push_back(std::move(p));
  };
  for (const VisualMesh& m : visuals.meshes) add(m, false);
  if (scene) {
    for (const VisualMesh& m : scene->visuals) add(m, true);
  }
  v.matter.setShowDefaultGeometry(false);  // no body frames: only the robot's own visuals
  v.system.realizeTopology();
  v.state = v.system.getDefaultState();
  // The visualizer is a separate process fed through a pipe: if its window is closed, writes
  // must fail with EPIPE (draw() then throws) instead of killing this process.
  std::signal(SIGPIPE, SIG_IGN);
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    throw std::runtime_error(
        "--visualize needs a display, and DISPLAY is not set: run it in a desktop session (or "
        "under Xvfb), or use --serve for the browser view");
  }
  try {
    v.viz = std::make_unique<SimTK::Visualizer>(v.system);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("cannot start Simbody's visualizer on DISPLAY=") +
                             display + " (simbody-visualizer, GLUT): " + e.what());
  }
  v.viz->setShutdownWhenDestructed(true);
  v.viz->setSystemUpDirection(SimTK::ZAxis);
  v.viz->setBackgroundType(SimTK::Visualizer::SolidColor);
  v.viz->setBackgroundColor(SimTK::Vec3(0.95, 0.95, 0.97));
  v.viz->setWindowTitle(title);
  v.viz->setMode(SimTK::Visualizer::PassThrough);
  v.decorations = new TwinDecorations(std::move(pieces), indices);
  v.viz->addDecorationGenerator(v.decorations);
  // The first frame, with the robot's own visuals and the scene's, frames the camera.
  ViewState home;
  home.num_joints = std::min(model.getNumJoints(), ViewState::kMaxJoints);
  draw(home);
  // The visualizer runs in its own process: give it the frame before framing the camera on it.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  v.viz->zoomCameraToShowAllGeometry();
  // The zoom leaves a wide margin around the robot; a narrower field of view fills the window.
  v.viz->setCameraFieldOfView(0.4);
}

DesktopView::~DesktopView() {
  // Close the window now: Simbody's listener thread keeps a reference to the Visualizer, so its
  // own shutdown-on-destruction never runs. Writing to a window that is already gone throws.
  try {
    if (impl_ && impl_->viz) impl_->viz->shutdown();
  } catch (...) {
  }
  // The window process does not always act on the message before we exit: end our own
  // simbody-visualizer children so no window outlives the app.
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", ec)) {
    std::ifstream stat(entry.path() / "stat");
    std::string pid, comm, state;
    long ppid = 0;
    if (!(stat >> pid >> comm >> state >> ppid)) continue;
    if (ppid == static_cast<long>(getpid()) && comm.rfind("(simbody-visuali", 0) == 0) {
      kill(static_cast<pid_t>(std::stol(pid)), SIGTERM);
    }
  }
}

void DesktopView::draw(const ViewState& view) {
  Impl& v = *impl_;
  const int n = std::min(view.num_joints, static_cast<int>(v.bodies.size()));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(v.model.getNumJoints());
  for (int i = 0; i < n; ++i) q[i] = view.q[static_cast<std::size_t>(i)];
  const std::vector<Eigen::Isometry3d> X_RC = v.model.calcBodyPoses(q);
  for (std::size_t i = 0; i < v.bodies.size(); ++i) {
    v.bodies[i].setQToFitTransform(v.state, toTransform(X_RC[i]));
  }
  v.state.setTime(view.t_s);
  v.system.realize(v.state, SimTK::Stage::Position);
  v.decorations->setView(view);
  v.viz->drawFrameNow(v.state);
}

}  // namespace haptictwin
