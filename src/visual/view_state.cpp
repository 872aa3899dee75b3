#include "haptictwin/visual/view_state.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <vector>

#include "haptictwin/io/json.hpp"
#include "haptictwin/io/pose_columns.hpp"

namespace haptictwin {
namespace {

// The pose X as [p (m), quat w, x, y, z] (storePose's order).
Json poseJson(const Eigen::Isometry3d& X) {
  std::array<double, 7> v;
  storePose(X, v.data());
  return v;
}

// The first n entries of a (n <= its size), as numbers of type T.
template <class T, class Array>
Json firstJson(const Array& a, int n) {
  return std::vector<T>(a.begin(), a.begin() + n);
}

}  // namespace

void fillViewState(const Twin& twin, const char* state, ViewState& view) noexcept {
  view.t_s = twin.getTime();
  view.num_joints = std::min(twin.getModel().getNumJoints(), ViewState::kMaxJoints);
  for (int i = 0; i < view.num_joints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    view.q[k] = twin.getQ()[i];
    view.qd[k] = twin.getQd()[i];
    view.limit[k] = static_cast<std::int8_t>(twin.getLimitStates()[k]);
  }
  storePose(twin.getX_RE(), view.X_RE.data());
  for (int k = 0; k < 6; ++k)
    view.wrench_E_R[static_cast<std::size_t>(k)] = twin.getWrench_E_R()[k];
  view.bodies_in_contact = twin.getEngine().getContactReport().bodies_in_contact;
  std::strncpy(view.state, state, sizeof(view.state) - 1);
  view.state[sizeof(view.state) - 1] = '\0';
}

// The viewer thread calls this, never the loop thread (which only fills a ViewState and writes
// the triple buffer): building a Json allocates, and here that is fine.
std::string toViewJson(const RobotModel& model, const ViewState& view) {
  const int n = view.num_joints;
  Json bodies = Json::array({poseJson(Eigen::Isometry3d::Identity())});
  if (n == model.getNumJoints()) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = view.q[static_cast<std::size_t>(i)];
    for (const Eigen::Isometry3d& X : model.calcBodyPoses(q)) bodies.push_back(poseJson(X));
  }
  const Json out = {{"t", view.t_s},
                    {"state", static_cast<const char*>(view.state)},
                    {"q", firstJson<double>(view.q, n)},
                    {"qd", firstJson<double>(view.qd, n)},
                    {"limit", firstJson<int>(view.limit, n)},
                    {"bodies", std::move(bodies)},
                    {"X_RE", view.X_RE},
                    {"wrench_E_R", view.wrench_E_R},
                    {"bodies_in_contact", view.bodies_in_contact}};
  return toCompactJson(out);
}

}  // namespace haptictwin
