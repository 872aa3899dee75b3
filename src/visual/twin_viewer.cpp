#include "haptictwin/visual/twin_viewer.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "haptictwin/contact/scene.hpp"
#include "haptictwin/io/host_port.hpp"
#include "haptictwin/io/json.hpp"
#include "haptictwin/visual/desktop_view.hpp"
#include "haptictwin/visual/gltf_export.hpp"
#include "haptictwin/visual/web_view_server.hpp"

#ifndef HAPTICTWIN_DEFAULT_WEB_DIRS
#define HAPTICTWIN_DEFAULT_WEB_DIRS ""
#endif

namespace haptictwin {

std::string defaultWebDir() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("HAPTICTWIN_WEB_DIR")) candidates.emplace_back(env);
  std::stringstream list(HAPTICTWIN_DEFAULT_WEB_DIRS);
  for (std::string dir; std::getline(list, dir, ':');) {
    if (!dir.empty()) candidates.push_back(dir);
  }
  for (const std::string& dir : candidates) {
    if (std::filesystem::exists(std::filesystem::path(dir) / "index.html")) return dir;
  }
  return "";
}

std::string makeViewModelJson(const RobotModel& model, const VisualModel& visuals,
                              const Scene* scene) {
  Json joints = Json::array(), bodies = Json::array({"body_base"});
  for (int i = 0; i < model.getNumJoints(); ++i) {
    const Joint& j = model.getJoint(i);
    // A continuous joint's infinite limits are written as null (what web/src reads as "none").
    joints.push_back({{"name", j.name},
                      {"type", toString(j.type)},
                      {"lower", j.lower},
                      {"upper", j.upper},
                      {"unit", j.type == JointType::kPrismatic ? "m" : "rad"}});
    bodies.push_back("body_" + std::to_string(i));
  }
  Json out = {{"name", model.getRobotName()}, {"frame", "R"},
              {"scale", model.getScale()},    {"joints", std::move(joints)},
              {"bodies", std::move(bodies)},  {"mesh_url", "/api/model.glb"},
              {"warnings", visuals.warnings}};
  out["scene"] = scene ? Json{{"file", scene->source},
                              {"sha256", scene->sha256},
                              {"visuals", scene->visuals.size()}}
                       : Json();
  return toCompactJson(out);
}

TwinViewer::TwinViewer(std::shared_ptr<const RobotModel> model, const VisualModel& visuals,
                       const ViewerOptions& options, const Scene* scene)
    : model_(std::move(model)), options_(options) {
  if (!(options_.frame_rate_hz > 0.0)) {
    throw std::invalid_argument("viewer frame rate must be positive");
  }
  if (model_->getNumJoints() > ViewState::kMaxJoints) {
    throw std::invalid_argument(
        "the views show chains of at most " + std::to_string(ViewState::kMaxJoints) + " joints; '" +
        model_->getRobotName() + "' has " + std::to_string(model_->getNumJoints()));
  }
  if (!options_.serve.empty()) {
    // A bare port serves the loopback only: every other interface only when asked for.
    const HostPort where = parseHostPort("serve", options_.serve, "127.0.0.1");
    WebViewContent content;
    content.static_dir = options_.web_dir.empty() ? defaultWebDir() : options_.web_dir;
    if (content.static_dir.empty()) {
      throw std::runtime_error(
          "--serve: no built browser view found (web/dist/index.html); build it with "
          "'cd web && npm ci && npm run build' (tools/install-deps.sh does), or set "
          "HAPTICTWIN_WEB_DIR");
    }
    content.model_json = makeViewModelJson(*model_, visuals, scene);
    content.model_glb = exportGlb(visuals, scene);
    // The server's cap sits above the viewer's rate, so timing jitter never drops a frame.
    server_ = std::make_unique<WebViewServer>(where.host, where.port, std::move(content),
                                              2.0 * options_.frame_rate_hz, options_.web_limits);
  }
  if (options_.desktop)
    desktop_ = std::make_unique<DesktopView>(*model_, visuals, options_.title, scene);
  thread_ = std::thread([this] { run(); });
}

TwinViewer::~TwinViewer() {
  stop();
}

std::string TwinViewer::getUrl() const {
  return server_ ? server_->getUrl() : "";
}

void TwinViewer::run() {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / options_.frame_rate_hz));
  auto next = std::chrono::steady_clock::now();
  ViewState view;
  bool have = false;
  for (;;) {
    const bool stopping = stop_.load();
    if (buffer_.read(view)) have = true;
    if (have) {
      if (server_) server_->publish(toViewJson(*model_, view));
      if (desktop_) {
        try {
          desktop_->draw(view);
        } catch (const std::exception& e) {
          // The window was closed (or its process died): the session and the browser view go on.
          std::fprintf(stderr, "haptictwin: the desktop view stopped: %s\n", e.what());
          desktop_.reset();
        }
      }
      frames_.fetch_add(1);
    }
    if (stopping) break;
    // A late frame is not made up for with a burst: the schedule restarts from now.
    next = std::max(next + period, std::chrono::steady_clock::now());
    std::this_thread::sleep_until(next);
  }
}

void TwinViewer::stop() {
  if (thread_.joinable()) {
    stop_ = true;
    thread_.join();
  }
  desktop_.reset();
  if (server_) server_->stop();
}

}  // namespace haptictwin
