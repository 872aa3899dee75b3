#include "haptictwin/visual/view_state.hpp"

#include "haptictwin/io/pose_columns.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>

namespace haptictwin {
namespace {

void put(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, r.ptr);
}

void putPose(std::string& out, const Eigen::Isometry3d& X) {
  double v[7];
  storePose(X, v);
  out += '[';
  for (int k = 0; k < 7; ++k) {
    if (k) out += ',';
    put(out, v[k]);
  }
  out += ']';
}

template <class Array>
void putArray(std::string& out, const Array& a, int n) {
  out += '[';
  for (int i = 0; i < n; ++i) {
    if (i) out += ',';
    put(out, static_cast<double>(a[static_cast<std::size_t>(i)]));
  }
  out += ']';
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
  std::strncpy(view.state, state, sizeof(view.state) - 1);
  view.state[sizeof(view.state) - 1] = '\0';
}

std::string toViewJson(const RobotModel& model, const ViewState& view) {
  const int n = view.num_joints;
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = view.q[static_cast<std::size_t>(i)];
  std::string out;
  out.reserve(256 + 160 * static_cast<std::size_t>(n));
  out += "{\"t\":";
  put(out, view.t_s);
  out += ",\"state\":\"";
  out += view.state;
  out += "\",\"q\":";
  putArray(out, view.q, n);
  out += ",\"qd\":";
  putArray(out, view.qd, n);
  out += ",\"limit\":";
  putArray(out, view.limit, n);
  out += ",\"bodies\":[";
  putPose(out, Eigen::Isometry3d::Identity());
  if (n == model.getNumJoints()) {
    for (const Eigen::Isometry3d& X : model.calcBodyPoses(q)) {
      out += ',';
      putPose(out, X);
    }
  }
  out += "],\"X_RE\":";
  putArray(out, view.X_RE, 7);
  out += ",\"wrench_E_R\":";
  putArray(out, view.wrench_E_R, 6);
  out += '}';
  return out;
}

}  // namespace haptictwin
