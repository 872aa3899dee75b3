// The twin in Simbody's Visualizer (a separate simbody-visualizer window): the URDF visuals on
// their bodies, the scene's visuals (when given) as decorations on Ground (frame R), the
// operator's wrench as an arrow at E, the bodies after a joint that sits at a limit drawn in red
// and the bodies in contact (ViewState::bodies_in_contact) in magenta, which wins over red. Display
// only: the view has its own Simbody system of free bodies placed at the twin's body poses, so it
// never touches the engine.
#pragma once

#include <memory>
#include <string>

#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/visual/view_state.hpp"
#include "haptictwin/visual/visual_model.hpp"

namespace haptictwin {

struct Scene;

/// The desktop view's colour of a body in contact (and the browser's emissive tint), RGB 0..1.
inline constexpr float kContactColour[3] = {0.85f, 0.1f, 0.85f};

class DesktopView {
 public:
  /// Opens the visualizer window titled `title`, with `scene`'s visuals when given (copied: the
  /// scene need not outlive the call). Throws std::runtime_error when Simbody cannot start its
  /// visualizer (no simbody-visualizer binary, no display).
  DesktopView(const RobotModel& model, const VisualModel& visuals, const std::string& title,
              const Scene* scene = nullptr);
  ~DesktopView();
  DesktopView(const DesktopView&) = delete;
  DesktopView& operator=(const DesktopView&) = delete;

  /// Draws one frame now (the caller paces it, e.g. 30 Hz).
  void draw(const ViewState& view);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptictwin
