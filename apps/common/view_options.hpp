// --visualize, --serve, --mesh-path, --web-dir and the browser view's limits for every app
// (docs/visual.md): opens the desktop and/or browser views of the twin and paces a simulated
// session to real time so it can be watched.
#pragma once

#include <boost/program_options.hpp>
#include <chrono>
#include <memory>
#include <ostream>
#include <string>

#include "app_options.hpp"
#include "haptictwin/visual/twin_viewer.hpp"
#include "haptictwin/visual/web_view_server.hpp"
#include "option_table.hpp"

namespace haptictwin::app {

struct ViewOptions {
  bool visualize = false;
  std::string serve;
  std::string mesh_path;  ///< extra mesh search directories, ':' separated
  std::string web_dir;
  double hold_s = 0.0;  ///< keep the views open this long after the session (s)
  /// --web-max-connections (0: from the descriptor limit) and --web-idle-timeout (s); the
  /// other limits keep WebViewLimits' defaults.
  WebViewLimits web_limits;
  bool any() const { return visualize || !serve.empty(); }
};

/// --visualize, --serve, --mesh-path, --web-dir, --hold, --web-max-connections,
/// --web-idle-timeout.
const OptionTable<ViewOptions>& viewOptionTable();
void addViewOptions(boost::program_options::options_description& desc, ViewOptions& v);

/// Where the model's meshes are looked up: the URDF file's directory (none for a built-in model),
/// then --mesh-path, then defaultMeshSearchPath().
VisualOptions meshLookup(const ModelOptions& model_options, const ViewOptions& v);

/// Loads the model's visuals (warnings to `log`) and opens the requested views, drawing `scene`
/// when given (read only here); null when no view was asked for. Prints the browser view's URL.
std::unique_ptr<TwinViewer> openViewer(const ModelOptions& model_options,
                                       std::shared_ptr<const RobotModel> model,
                                       const ViewOptions& v, const std::string& title,
                                       std::ostream& log, const Scene* scene = nullptr);

/// One line on `out` with the browser view's connection cap and counters (refused at the cap,
/// timed out, slow WebSocket clients dropped, oversized requests, paths outside the served tree);
/// nothing without a browser view.
void printWebViewCounters(const TwinViewer& viewer, std::ostream& out);

/// Sleeps until `t_s` of simulated time has passed since `start` in wall time: 1x playback.
void paceTo(std::chrono::steady_clock::time_point start, double t_s);

}  // namespace haptictwin::app
