// The views of a running twin (docs/visual.md): Simbody's desktop Visualizer and/or the browser
// view served from this process, fed from a 30 Hz viewer thread. The loop only writes a
// ViewState into a TripleBuffer each step (lock-free, no allocation); everything else happens
// on the viewer thread.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/visual/triple_buffer.hpp"
#include "haptictwin/visual/view_state.hpp"
#include "haptictwin/visual/visual_model.hpp"
#include "haptictwin/visual/web_view_server.hpp"

namespace haptictwin {

class DesktopView;
struct Scene;

struct ViewerOptions {
  bool desktop = false;         ///< open Simbody's Visualizer
  std::string serve;            ///< "" or [ADDRESS:]PORT of the browser view (port 0: any)
  std::string web_dir;          ///< the built front-end (web/dist); "" = the default
  double frame_rate_hz = 50.0;  ///< frames per second of both views (Hz)
  WebViewLimits web_limits;     ///< the browser view's connection cap and timeouts
  std::string title = "HapticTwin";
};

/// The built front-end: HAPTICTWIN_WEB_DIR if set, else the source tree's web/dist, else the
/// installed share/haptictwin/web; "" when none has an index.html.
std::string defaultWebDir();

/// The model description of the browser view's /api/model (docs/visual.md); "scene" is null
/// without a scene, else {"file", "sha256", "visuals"} (the file as given, its sha256, the number
/// of Scene::visuals).
std::string makeViewModelJson(const RobotModel& model, const VisualModel& visuals,
                              const Scene* scene = nullptr);

class TwinViewer {
 public:
  /// Opens the requested views; with `scene`, both draw the scene's visuals (fixed in R). The
  /// scene is read here only (the views keep copies). Throws std::runtime_error naming what
  /// failed (no display for the desktop view, address in use or no built front-end for the
  /// browser view).
  TwinViewer(std::shared_ptr<const RobotModel> model, const VisualModel& visuals,
             const ViewerOptions& options, const Scene* scene = nullptr);
  ~TwinViewer();
  TwinViewer(const TwinViewer&) = delete;
  TwinViewer& operator=(const TwinViewer&) = delete;

  /// The loop's side: the newest state, copied. Never blocks, allocates or throws.
  void publish(const ViewState& view) noexcept { buffer_.write(view); }
  TripleBuffer<ViewState>& getBuffer() { return buffer_; }

  /// "http://127.0.0.1:PORT/" of the browser view, "" without one.
  std::string getUrl() const;
  /// The browser view's server (its limits and counters), nullptr without one.
  const WebViewServer* getWebServer() const { return server_.get(); }
  /// Frames the viewer thread has drawn or sent.
  std::uint64_t getNumFrames() const { return frames_.load(); }
  /// Stops the viewer thread after showing the newest state once more.
  void stop();

 private:
  void run();

  std::shared_ptr<const RobotModel> model_;
  ViewerOptions options_;
  TripleBuffer<ViewState> buffer_;
  std::unique_ptr<DesktopView> desktop_;
  std::unique_ptr<WebViewServer> server_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> frames_{0};
};

}  // namespace haptictwin
