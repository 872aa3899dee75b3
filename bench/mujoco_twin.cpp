#include "mujoco_twin.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <locale>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "haptictwin/model/artificial_inertia.hpp"

namespace haptictwin {
namespace bench {
namespace {

constexpr const char* kUrdfName = "haptictwin_mujoco_twin.urdf";

// Text safe inside an XML attribute value.
std::string xmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// URDF roll-pitch-yaw (fixed axes x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation.
Eigen::Vector3d toRpy(const Eigen::Matrix3d& R) {
  const double c_pitch = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), c_pitch);
  if (c_pitch < 1e-12) {
    // Gimbal lock: only roll -+ yaw is defined; put it all into roll.
    return Eigen::Vector3d(std::atan2(-R(1, 2), R(1, 1)), pitch, 0.0);
  }
  return Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}

// Adding 0.0 turns -0 into 0, so that the text shows no "-0".
void writeVector(std::ostream& os, const Eigen::Vector3d& v) {
  os << v.x() + 0.0 << ' ' << v.y() + 0.0 << ' ' << v.z() + 0.0;
}

bool near(double a, double b, double tol) {
  return std::abs(a - b) <= tol * std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

Eigen::Matrix3d quatToMatrix(const mjtNum* quat) {
  mjtNum mat[9];
  mju_quat2Mat(mat, quat);
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = mat[3 * r + c];
  return R;
}

Eigen::Isometry3d bodyPose(const mjData* d, int body) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = d->xmat[9 * body + 3 * r + c];
    X.translation()[r] = d->xpos[3 * body + r];
  }
  return X;
}

[[noreturn]] void fail(const RobotModel& model, const std::string& what) {
  throw std::runtime_error("MujocoTwin (" + model.getRobotName() + "): " + what);
}

// MuJoCo's own VFS, freed on every path.
struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

mjModel* loadModel(const RobotModel& model, const std::string& urdf) {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kUrdfName, static_cast<int>(urdf.size())) != 0) {
    fail(model, "cannot create the URDF file in MuJoCo's VFS");
  }
  const int index = mj_findFileVFS(vfs.get(), kUrdfName);
  if (index < 0) fail(model, "URDF file not found in MuJoCo's VFS");
  std::memcpy(vfs->filedata[index], urdf.data(), urdf.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(kUrdfName, vfs.get(), error, sizeof(error));
  if (m == nullptr) fail(model, std::string("MuJoCo cannot load the URDF: ") + error);
  return m;
}

// Checks that MuJoCo compiled the chain we meant: throws naming the first mismatch.
void checkCompiledModel(const RobotModel& model, const TwinParameters& params, const mjModel* m,
                        const std::vector<int>& joint_ids) {
  const int n = model.getNumJoints();
  if (m->nq != n || m->nv != n || m->njnt != n) {
    fail(model, "MuJoCo model has nq=" + std::to_string(m->nq) + ", nv=" + std::to_string(m->nv) +
                    ", njnt=" + std::to_string(m->njnt) + " for " + std::to_string(n) + " joints");
  }
  if (m->ngeom != 0 || m->nu != 0 || m->neq != 0 || m->ntendon != 0) {
    fail(model, "MuJoCo model has geoms, actuators, equalities or tendons");
  }
  if (m->nbody != n + 2) {  // world, base link, one per moving body
    fail(model, "MuJoCo model has " + std::to_string(m->nbody) + " bodies, expected " +
                    std::to_string(n + 2));
  }
  constexpr double kTol = 1e-12;
  const std::vector<BodyInertia> inertia = calcArtificialInertia(model, params);
  int parent = -1;
  for (int i = 0; i < n; ++i) {
    const Joint& j = model.getJoint(i);
    const int jid = joint_ids[static_cast<size_t>(i)];
    const int body = m->jnt_bodyid[jid];
    const std::string where = "joint '" + j.name + "': ";
    const int expected_type = j.type == JointType::kPrismatic ? mjJNT_SLIDE : mjJNT_HINGE;
    if (m->jnt_type[jid] != expected_type) fail(model, where + "wrong MuJoCo joint type");
    if (m->body_jntnum[body] != 1) fail(model, where + "its body has more than one joint");
    const char* body_name = mj_id2name(m, mjOBJ_BODY, body);
    if (body_name == nullptr || j.child_link != body_name) {
      fail(model, where + "MuJoCo body is not link '" + j.child_link + "'");
    }
    if (i > 0 && m->body_parentid[body] != parent) fail(model, where + "wrong parent body");
    if (i == 0 && m->body_parentid[m->body_parentid[body]] != 0) {
      fail(model, where + "the base link is not attached to the world");
    }
    parent = body;

    // Joint at the body origin, along the axis.
    for (int k = 0; k < 3; ++k) {
      if (!near(m->jnt_pos[3 * jid + k], 0.0, kTol) ||
          !near(m->jnt_axis[3 * jid + k], j.axis[k], kTol)) {
        fail(model, where + "joint position or axis differs");
      }
    }
    // Limits.
    const bool limited = m->jnt_limited[jid] != 0;
    if (limited != j.hasPositionLimits()) {
      fail(model, where + "jnt_limited=" + std::to_string(m->jnt_limited[jid]) +
                      " does not match the model");
    }
    if (limited && (!near(m->jnt_range[2 * jid], j.lower, kTol) ||
                    !near(m->jnt_range[2 * jid + 1], j.upper, kTol))) {
      fail(model, where + "jnt_range differs from the model's limits");
    }
    const int dof = m->jnt_dofadr[jid];
    if (!near(m->dof_damping[dof], params.d_joint, kTol) || m->dof_armature[dof] != 0.0 ||
        m->dof_frictionloss[dof] != 0.0) {
      fail(model, where + "damping, armature or friction loss differs");
    }
    // Body frame relative to the parent body frame = X_PJ.
    const Eigen::Matrix3d R_PB = quatToMatrix(m->body_quat + 4 * body);
    for (int k = 0; k < 3; ++k) {
      if (!near(m->body_pos[3 * body + k], j.X_PJ.translation()[k], kTol)) {
        fail(model, where + "body position differs from the joint origin");
      }
    }
    if ((R_PB - j.X_PJ.linear()).cwiseAbs().maxCoeff() > 1e-12) {
      fail(model, where + "body orientation differs from the joint origin");
    }
    // Mass properties: I_com = R_BI diag(body_inertia) R_BI^T, COM at body_ipos.
    const BodyInertia& bi = inertia[static_cast<size_t>(i)];
    if (!near(m->body_mass[body], bi.mass_kg, kTol)) fail(model, where + "mass differs");
    const Eigen::Matrix3d R_BI = quatToMatrix(m->body_iquat + 4 * body);
    const Eigen::Vector3d diag(m->body_inertia[3 * body], m->body_inertia[3 * body + 1],
                               m->body_inertia[3 * body + 2]);
    const Eigen::Matrix3d I_com = R_BI * diag.asDiagonal() * R_BI.transpose();
    const double I_scale = std::max(1e-12, bi.I_com.cwiseAbs().maxCoeff());
    if ((I_com - bi.I_com).cwiseAbs().maxCoeff() > 1e-9 * I_scale) {
      fail(model, where + "rotational inertia differs");
    }
    for (int k = 0; k < 3; ++k) {
      if (!near(m->body_ipos[3 * body + k], bi.p_com[k], kTol)) {
        fail(model, where + "centre of mass differs");
      }
    }
  }
}

}  // namespace

std::string makeMujocoUrdf(const RobotModel& model, const TwinParameters& params) {
  const std::vector<BodyInertia> inertia = calcArtificialInertia(model, params);
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os << std::setprecision(17);
  os << "<?xml version=\"1.0\"?>\n";
  os << "<robot name=\"" << xmlEscape(model.getRobotName()) << "_mujoco_twin\">\n";
  os << "  <mujoco>\n    <compiler discardvisual=\"true\" fusestatic=\"false\"/>\n  </mujoco>\n";
  os << "  <link name=\"" << xmlEscape(model.getBaseLink()) << "\"/>\n";
  std::string parent = model.getBaseLink();
  for (int i = 0; i < model.getNumJoints(); ++i) {
    const Joint& j = model.getJoint(i);
    const BodyInertia& b = inertia[static_cast<size_t>(i)];
    const Eigen::Matrix3d& I = b.I_com;
    os << "  <link name=\"" << xmlEscape(j.child_link) << "\">\n";
    os << "    <inertial>\n";
    os << "      <origin xyz=\"";
    writeVector(os, b.p_com);
    os << "\" rpy=\"0 0 0\"/>\n";
    os << "      <mass value=\"" << b.mass_kg << "\"/>\n";
    os << "      <inertia ixx=\"" << I(0, 0) << "\" ixy=\"" << I(0, 1) << "\" ixz=\"" << I(0, 2)
       << "\" iyy=\"" << I(1, 1) << "\" iyz=\"" << I(1, 2) << "\" izz=\"" << I(2, 2) << "\"/>\n";
    os << "    </inertial>\n";
    os << "  </link>\n";
    os << "  <joint name=\"" << xmlEscape(j.name) << "\" type=\"" << toString(j.type) << "\">\n";
    os << "    <parent link=\"" << xmlEscape(parent) << "\"/>\n";
    os << "    <child link=\"" << xmlEscape(j.child_link) << "\"/>\n";
    os << "    <origin xyz=\"";
    writeVector(os, j.X_PJ.translation());
    os << "\" rpy=\"";
    writeVector(os, toRpy(j.X_PJ.linear()));
    os << "\"/>\n";
    os << "    <axis xyz=\"";
    writeVector(os, j.axis);
    os << "\"/>\n";
    if (j.hasPositionLimits()) {
      os << "    <limit lower=\"" << j.lower << "\" upper=\"" << j.upper << "\" effort=\""
         << j.effort_limit << "\" velocity=\"" << j.velocity_limit << "\"/>\n";
    }
    os << "    <dynamics damping=\"" << params.d_joint << "\"/>\n";
    os << "  </joint>\n";
    parent = j.child_link;
  }
  os << "</robot>\n";
  return os.str();
}

MujocoTwin::MujocoTwin(const RobotModel& model, const TwinParameters& params, double dt_s,
                       const Eigen::VectorXd& q0)
    : n_(model.getNumJoints()),
      X_CE_(model.getX_CE()),
      d_cart_p_(params.d_cart_p_Nspm),
      d_cart_theta_(params.d_cart_theta_Nmsprad) {
  params.validate();
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("MujocoTwin: dt_s must be finite and > 0");
  }
  const Eigen::VectorXd q_start = model.checkConfiguration(q0);

  m_ = loadModel(model, makeMujocoUrdf(model, params));
  try {
    std::vector<int> joint_ids;
    for (const Joint& j : model.getJoints()) {
      const int jid = mj_name2id(m_, mjOBJ_JOINT, j.name.c_str());
      if (jid < 0) fail(model, "joint '" + j.name + "' is missing from the MuJoCo model");
      joint_ids.push_back(jid);
      qpos_adr_.push_back(m_->jnt_qposadr[jid]);
      dof_adr_.push_back(m_->jnt_dofadr[jid]);
    }
    checkCompiledModel(model, params, m_, joint_ids);
    end_body_ = m_->jnt_bodyid[joint_ids.back()];

    m_->opt.timestep = dt_s;
    m_->opt.gravity[0] = m_->opt.gravity[1] = m_->opt.gravity[2] = 0.0;
    m_->opt.integrator = mjINT_EULER;
    m_->opt.disableflags |= mjDSBL_CONTACT;  // there are no geoms; skip collision entirely

    d_ = mj_makeData(m_);
    if (d_ == nullptr) fail(model, "mj_makeData failed");
    mj_resetData(m_, d_);
    for (int i = 0; i < n_; ++i) {
      d_->qpos[qpos_adr_[static_cast<size_t>(i)]] = q_start[i];
      d_->qvel[dof_adr_[static_cast<size_t>(i)]] = 0.0;
    }
    // Invariant kept by step(): positions and velocities are computed for the current state.
    mj_forward(m_, d_);

    // The body frames must compose like our chain.
    const std::vector<Eigen::Isometry3d> X_RC = model.calcBodyPoses(q_start);
    for (int i = 0; i < n_; ++i) {
      const Eigen::Isometry3d X = bodyPose(d_, m_->jnt_bodyid[joint_ids[static_cast<size_t>(i)]]);
      const Eigen::Isometry3d& ref = X_RC[static_cast<size_t>(i)];
      if ((X.matrix() - ref.matrix()).cwiseAbs().maxCoeff() > 1e-9) {
        fail(model, "MuJoCo's pose of link '" + model.getJoint(i).child_link +
                        "' differs from the model's forward kinematics");
      }
    }
    q_.resize(n_);
    qd_.resize(n_);
    readState();
  } catch (...) {
    if (d_ != nullptr) mj_deleteData(d_);
    mj_deleteModel(m_);
    throw;
  }
}

MujocoTwin::~MujocoTwin() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

void MujocoTwin::step(const Vector6d& wrench_E_R) {
  // Velocity of the end body at its centre of mass, [w; v] in world orientation, from the
  // current state (mj_step1 of the previous call, or mj_forward, computed it).
  mjtNum vel_com[6];
  mj_objectVelocity(m_, d_, mjOBJ_BODY, end_body_, vel_com, 0);
  const Eigen::Map<const Eigen::Vector3d> w(vel_com);
  const Eigen::Map<const Eigen::Vector3d> v_com(vel_com + 3);
  const Eigen::Map<const Eigen::Vector3d> p_com(d_->xipos + 3 * end_body_);
  const Eigen::Map<const Eigen::Vector3d> p_body(d_->xpos + 3 * end_body_);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_RC(d_->xmat +
                                                                            9 * end_body_);
  const Eigen::Vector3d p_E = p_body + R_RC * X_CE_.translation();
  const Eigen::Vector3d r_com_E = p_E - p_com;
  const Eigen::Vector3d v_E = v_com + w.cross(r_com_E);

  const Eigen::Vector3d f = wrench_E_R.head<3>() - d_cart_p_ * v_E;
  const Eigen::Vector3d m = wrench_E_R.tail<3>() - d_cart_theta_ * w;
  Eigen::Map<Eigen::Vector3d> f_out(d_->xfrc_applied + 6 * end_body_);
  Eigen::Map<Eigen::Vector3d> m_out(d_->xfrc_applied + 6 * end_body_ + 3);
  f_out = f;
  m_out = m + r_com_E.cross(f);

  // mj_step split in its two halves (identical to mj_step for the Euler integrator): forces,
  // acceleration, constraints and integration for this state, then positions and velocities
  // for the new state, so that getQ(), calcX_RE() and the next step's velocities are current.
  mj_step2(m_, d_);
  mj_step1(m_, d_);
  readState();
}

void MujocoTwin::setState(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  if (q.size() != n_ || qd.size() != n_) {
    throw std::invalid_argument("MujocoTwin::setState: q and qd need one entry per joint");
  }
  for (int i = 0; i < n_; ++i) {
    d_->qpos[qpos_adr_[static_cast<size_t>(i)]] = q[i];
    d_->qvel[dof_adr_[static_cast<size_t>(i)]] = qd[i];
  }
  mju_zero(d_->qacc_warmstart, m_->nv);
  mj_forward(m_, d_);
  readState();
}

Eigen::Isometry3d MujocoTwin::calcX_RE() const {
  return bodyPose(d_, end_body_) * X_CE_;
}

int MujocoTwin::getNumLimitsActive() const {
  int count = 0;
  for (int i = 0; i < d_->nefc; ++i) {
    if (d_->efc_type[i] == mjCNSTR_LIMIT_JOINT) ++count;
  }
  return count;
}

void MujocoTwin::readState() {
  for (int i = 0; i < n_; ++i) {
    q_[i] = d_->qpos[qpos_adr_[static_cast<size_t>(i)]];
    qd_[i] = d_->qvel[dof_adr_[static_cast<size_t>(i)]];
  }
}

}  // namespace bench
}  // namespace haptictwin
