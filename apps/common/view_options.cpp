#include "view_options.hpp"

#include <sstream>
#include <thread>

#include "haptictwin/model/builtin_models.hpp"

namespace haptictwin::app {

namespace po = boost::program_options;

const OptionTable<ViewOptions>& viewOptionTable() {
  using V = ViewOptions;
  using L = WebViewLimits;
  static const OptionTable<V> table = concat(
      OptionTable<V>{
          flagEntry<V>("visualize", HT_MEMBER(V, visualize),
                       "show the twin in Simbody's visualizer window (needs a display); a "
                       "simulated session then runs in real time"),
          textEntry<V>("serve", HT_MEMBER(V, serve),
                       "serve the browser view (three.js, VR/AR) on [ADDRESS:]PORT, e.g. 8080 "
                       "(127.0.0.1 only) or 0.0.0.0:8080 (every interface); a simulated session "
                       "then runs in real time"),
          pathOrNameEntry<V>(
              "mesh-path", HT_MEMBER(V, mesh_path),
              "extra directories for package:// and relative mesh URIs, ':' separated "
              "(also HAPTICTWIN_MESH_PATH)"),
          pathOrNameEntry<V>("web-dir", HT_MEMBER(V, web_dir),
                             "the built browser view (default: web/dist of the build)"),
          numberEntry<V>("hold", HT_MEMBER(V, hold_s), "s",
                         "keep the views open this long after the session"),
      },
      project(
          OptionTable<L>{
              countEntry<L>("web-max-connections", HT_MEMBER(L, max_connections), kDimensionless,
                            "most browser-view connections open at once, HTTP and WebSocket "
                            "together; more are closed at accept (0: a quarter of the "
                            "descriptor limit `ulimit -n`, at most 256)",
                            0, kMaxWebConnections),
              numberEntry<L>("web-idle-timeout", HT_MEMBER(L, idle_timeout_s), "s",
                             "an HTTP connection of the browser view that sends no complete "
                             "request for this long is closed"),
          },
          &V::web_limits));
  return table;
}

void addViewOptions(po::options_description& desc, ViewOptions& v) {
  addOptions(desc, viewOptionTable(), v);
}

VisualOptions meshLookup(const ModelOptions& mo, const ViewOptions& v) {
  VisualOptions vo;
  if (!mo.urdf.empty()) vo.urdf_dir = urdfDirOf(mo.urdf);
  std::stringstream extra(v.mesh_path);
  for (std::string dir; std::getline(extra, dir, ':');) {
    if (!dir.empty()) vo.search_path.push_back(dir);
  }
  for (const std::string& dir : defaultMeshSearchPath()) vo.search_path.push_back(dir);
  return vo;
}

std::unique_ptr<TwinViewer> openViewer(const ModelOptions& mo,
                                       std::shared_ptr<const RobotModel> model,
                                       const ViewOptions& v, const std::string& title,
                                       std::ostream& log, const Scene* scene) {
  if (!v.any()) return nullptr;
  if (!v.serve.empty()) {
    // Only the cap can fail here: the timeout's option range is the server's.
    try {
      resolveWebViewLimits(v.web_limits);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--web-max-connections: ") + e.what());
    }
  }
  const VisualOptions vo = meshLookup(mo, v);
  const std::string urdf_text = readModelUrdf(mo);
  const VisualModel visuals = loadVisualModel(*model, urdf_text, vo);
  for (const std::string& w : visuals.warnings) log << "warning: " << w << "\n";
  ViewerOptions options;
  options.desktop = v.visualize;
  options.serve = v.serve;
  options.web_dir = v.web_dir;
  options.web_limits = v.web_limits;
  options.title = title;
  auto viewer = std::make_unique<TwinViewer>(std::move(model), visuals, options, scene);
  if (const WebViewServer* server = viewer->getWebServer()) {
    log << "browser view: " << server->getUrl() << " (listening on " << server->getListenAddress()
        << ")" << std::endl;
  }
  return viewer;
}

void printWebViewCounters(const TwinViewer& viewer, std::ostream& out) {
  const WebViewServer* server = viewer.getWebServer();
  if (server == nullptr) return;
  const WebViewCounters c = server->getCounters();
  out << "browser    at most " << server->getLimits().max_connections
      << " connections: " << c.refused_connections << " refused at the cap, "
      << c.timed_out_requests << " timed out, " << c.dropped_ws_clients
      << " WebSocket clients dropped (not reading), " << c.oversized_requests
      << " oversized requests, " << c.refused_paths << " paths outside the served tree refused\n";
}

void paceTo(std::chrono::steady_clock::time_point start, double t_s) {
  std::this_thread::sleep_until(start +
                                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(t_s)));
}

}  // namespace haptictwin::app
