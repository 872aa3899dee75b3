// The ROS 2 device's pure parts (no DDS): topic names, the domain, the config's checks, the
// haptic robot's kinematics from joint names and the scaled robot description.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptictwin/errors.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/model/haptic_robot_model.hpp"
#include "haptictwin/ros2/haptic_robot_kinematics.hpp"
#include "haptictwin/ros2/ros2_device_config.hpp"
#include "haptictwin/ros2/ros2_domain.hpp"
#include "haptictwin/ros2/ros2_names.hpp"
#include "haptictwin/ros2/ros2_robot_description.hpp"
#include "haptictwin/visual/visual_model.hpp"

namespace haptictwin {
namespace {

// The message of what `f` throws as E ("" when it throws nothing).
template <typename E, typename F>
std::string thrown(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

TEST(Ros2Names, RosTopicToDdsTopic) {
  EXPECT_EQ(toDdsTopicName("/tf"), "rt/tf");
  EXPECT_EQ(toDdsTopicName("/force_torque_sensor_broadcaster/wrench"),
            "rt/force_torque_sensor_broadcaster/wrench");
}

TEST(Ros2Names, AcceptsFullyQualifiedNames) {
  for (const char* name : {"/tf", "/a/b_c/D9", "/_x", "/joint_states"}) {
    EXPECT_NO_THROW(checkRos2TopicName("wrench_topic", name)) << name;
  }
}

TEST(Ros2Names, RefusesOthersNamingFieldAndText) {
  const struct {
    const char* name;
    const char* why;
  } cases[] = {{"", "is empty"},
               {"tf", "must be absolute"},
               {"/", "names no topic"},
               {"/a/", "must not end with '/'"},
               {"/a//b", "'//'"},
               {"/a/9b", "starting with a digit"},
               {"/a-b", "only letters, digits"},
               {"/a b", "only letters, digits"}};
  for (const auto& c : cases) {
    const std::string message =
        thrown<std::invalid_argument>([&] { checkRos2TopicName("pose_topic", c.name); });
    EXPECT_NE(message.find("pose_topic '" + std::string(c.name) + "'"), std::string::npos)
        << message;
    EXPECT_NE(message.find(c.why), std::string::npos) << c.name << ": " << message;
  }
}

TEST(Ros2Domain, ConfiguredThenEnvironmentThenZero) {
  EXPECT_EQ(resolveRos2DomainId(7, "12"), 7);
  EXPECT_EQ(resolveRos2DomainId(-1, "12"), 12);
  EXPECT_EQ(resolveRos2DomainId(-1, "232"), 232);
  EXPECT_EQ(resolveRos2DomainId(-1, "0"), 0);
  EXPECT_EQ(resolveRos2DomainId(-1, nullptr), 0);
  EXPECT_EQ(resolveRos2DomainId(-1, ""), 0);
}

// The range of a configured domain is checked where it is resolved, with one message for the
// device's and the publisher's config alike, before ROS_DOMAIN_ID is looked at.
TEST(Ros2Domain, RefusesAConfiguredDomainOutsideTheRangeWhateverRosDomainIdSays) {
  EXPECT_EQ(resolveRos2DomainId(232, "abc"), 232);
  EXPECT_EQ(resolveRos2DomainId(0, "abc"), 0);
  for (const int bad :
       {233, -2, std::numeric_limits<int>::max(), std::numeric_limits<int>::min()}) {
    for (const char* env : {static_cast<const char*>(nullptr), "12", "abc"}) {
      EXPECT_EQ(thrown<std::invalid_argument>([&] { resolveRos2DomainId(bad, env); }),
                "domain_id " + std::to_string(bad) +
                    " is not a DDS domain: give 0 to 232, or -1 for ROS_DOMAIN_ID");
    }
  }
}

TEST(Ros2Domain, RefusesBadRosDomainIdNamingItAndItsValue) {
  for (const char* bad : {"233", "-1", "abc", "1.5", " 3", "4x", "99999999999"}) {
    const std::string message =
        thrown<std::invalid_argument>([&] { resolveRos2DomainId(-1, bad); });
    EXPECT_NE(message.find("ROS_DOMAIN_ID '" + std::string(bad) + "'"), std::string::npos)
        << message;
    EXPECT_NE(message.find("0 to 232"), std::string::npos) << message;
  }
}

TEST(Ros2DeviceConfig, EnumWordsRoundTripAndUnknownOnesAreNamed) {
  for (const auto s : {FlangePoseSource::kJointState, FlangePoseSource::kPoseStamped})
    EXPECT_EQ(parseFlangePoseSource(toString(s)), s);
  for (const auto a : {WrenchAxes::kFlange, WrenchAxes::kBase})
    EXPECT_EQ(parseWrenchAxes(toString(a)), a);
  for (const auto r : {Ros2Reliability::kBestEffort, Ros2Reliability::kReliable})
    EXPECT_EQ(parseRos2Reliability(toString(r)), r);
  const std::string message =
      thrown<std::invalid_argument>([] { parseRos2Reliability("reliabel"); });
  EXPECT_NE(message.find("'reliabel'"), std::string::npos) << message;
  EXPECT_NE(message.find("best-effort, reliable"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'reliable'"), std::string::npos) << message;
  EXPECT_NE(thrown<std::invalid_argument>([] { parseWrenchAxes("tool"); }).find("flange, base"),
            std::string::npos);
  EXPECT_NE(thrown<std::invalid_argument>([] { parseFlangePoseSource("x"); }).find("joint-states"),
            std::string::npos);
}

TEST(Ros2DeviceConfig, DefaultsAreValid) {
  EXPECT_NO_THROW(Ros2DeviceConfig{}.validate());
}

TEST(Ros2DeviceConfig, ValidateNamesTheField) {
  const auto refusal = [](void (*change)(Ros2DeviceConfig&)) {
    Ros2DeviceConfig config;
    change(config);
    return thrown<std::invalid_argument>([&] { config.validate(); });
  };
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) { c.wrench_topic = "wrench"; }).find("wrench_topic"),
            std::string::npos);
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) { c.tf_topic = "/tf/"; }).find("tf_topic"),
            std::string::npos);
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) { c.target_topic = "//"; }).find("target_topic"),
            std::string::npos);
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) {
              c.twin_joint_state_topic = "/1";
            }).find("twin_joint_state_topic"),
            std::string::npos);
  EXPECT_NE(
      refusal([](Ros2DeviceConfig& c) { c.description_topic = ""; }).find("description_topic"),
      std::string::npos);
  EXPECT_NE(
      refusal([](Ros2DeviceConfig& c) { c.joint_state_topic = "js"; }).find("joint_state_topic"),
      std::string::npos);
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) {
              c.pose_source = FlangePoseSource::kPoseStamped;
              c.pose_topic = "p";
            }).find("pose_topic"),
            std::string::npos);
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) { c.sensor_frame = ""; }).find("sensor_frame"),
            std::string::npos);
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) { c.base_frame = ""; }).find("base_frame"),
            std::string::npos);
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) { c.robot.model = ""; }).find("robot.model"),
            std::string::npos);
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) { c.domain_id = 233; }).find("domain_id 233"),
            std::string::npos);
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) { c.domain_id = -2; }).find("domain_id -2"),
            std::string::npos);
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) { c.viewer_rate_hz = -1.0; }).find("viewer_rate_hz"),
            std::string::npos);
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) {
              c.viewer_rate_hz = std::numeric_limits<double>::infinity();
            }).find("viewer_rate_hz"),
            std::string::npos);
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) { c.max_pose_age_s = 0.0; }).find("max_pose_age_s"),
            std::string::npos);
  EXPECT_NE(
      refusal([](Ros2DeviceConfig& c) { c.reconnect_timeout_s = 0.0; }).find("reconnect_timeout_s"),
      std::string::npos);
  EXPECT_NE(refusal([](Ros2DeviceConfig& c) {
              c.reconnect_timeout_s = std::numeric_limits<double>::quiet_NaN();
            }).find("reconnect_timeout_s"),
            std::string::npos);
}

// ---- The haptic robot's forward kinematics from a JointState --------------------------------

class HapticRobotKinematicsTest : public ::testing::Test {
 protected:
  std::shared_ptr<const RobotModel> model =
      std::make_shared<const RobotModel>(loadHapticRobotModel(HapticRobotSpec{}));
  HapticRobotKinematics kinematics{model};
};

TEST_F(HapticRobotKinematicsTest, Ur16eBaseLinkToTool0) {
  EXPECT_EQ(model->getBaseLink(), "base_link");
  EXPECT_EQ(model->getTipLink(), "tool0");
  EXPECT_EQ(model->getScale(), 1.0);
  EXPECT_EQ(model->getNumJoints(), 6);
}

TEST_F(HapticRobotKinematicsTest, NamesInAnyOrderExtraNamesIgnored) {
  const Eigen::VectorXd q = (Eigen::VectorXd(6) << 0.1, -1.2, 1.3, -0.4, 0.5, -0.6).finished();
  // Reversed, with a gripper joint in the middle.
  std::vector<std::string> names;
  std::vector<double> positions;
  for (int j = 5; j >= 0; --j) {
    names.push_back(model->getJoint(j).name);
    positions.push_back(q[j]);
    if (j == 3) {
      names.push_back("finger_joint");
      positions.push_back(0.02);
    }
  }
  std::vector<const char*> pointers;
  for (const std::string& n : names) pointers.push_back(n.c_str());
  Eigen::Isometry3d X_HF = Eigen::Isometry3d::Identity();
  ASSERT_EQ(kinematics.calcX_HF(pointers.data(), pointers.size(), positions.data(),
                                positions.size(), X_HF, nullptr),
            HapticRobotKinematics::Result::kOk);
  // The same composition as RobotModel::calcX_RE: equal up to rounding of its 7 products (the
  // order of the names changes nothing), relative to the reach.
  const Eigen::Isometry3d expected = model->calcX_RE(q);
  const double tolerance = 8 * 7 * std::numeric_limits<double>::epsilon();
  EXPECT_LE((X_HF.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), tolerance);
}

TEST_F(HapticRobotKinematicsTest, MissingJointAndNonFiniteAreRefused) {
  std::vector<const char*> names;
  std::vector<double> positions;
  for (int j = 0; j < 6; ++j) {
    names.push_back(model->getJoint(j).name.c_str());
    positions.push_back(0.1 * j);
  }
  Eigen::Isometry3d X_HF = Eigen::Isometry3d::Identity();
  std::string missing;
  // The last name has no position: it counts as absent.
  EXPECT_EQ(kinematics.calcX_HF(names.data(), 6, positions.data(), 5, X_HF, &missing),
            HapticRobotKinematics::Result::kMissingJoint);
  EXPECT_EQ(missing, model->getJoint(5).name);
  EXPECT_EQ(kinematics.calcX_HF(names.data() + 1, 5, positions.data() + 1, 5, X_HF, &missing),
            HapticRobotKinematics::Result::kMissingJoint);
  EXPECT_EQ(missing, model->getJoint(0).name);
  positions[2] = std::nan("");
  EXPECT_EQ(kinematics.calcX_HF(names.data(), 6, positions.data(), 6, X_HF, &missing),
            HapticRobotKinematics::Result::kNonFinite);
  EXPECT_TRUE(X_HF.isApprox(Eigen::Isometry3d::Identity()));  // untouched
}

TEST(HapticRobotModel, RosBaseFrameIsUrDescriptionsBaseForTheBuiltinUr16eElseTheBaseLink) {
  Ros2DeviceConfig config;
  EXPECT_EQ(rosBaseFrameName(loadHapticRobotModel(config.robot)), "base");
  config.robot.model = "scara";
  const RobotModel scara = loadHapticRobotModel(config.robot);
  EXPECT_EQ(rosBaseFrameName(scara), scara.getBaseLink());
  // The ur16e from another source, or from another base link, is not the DH base.
  config.robot.model = "ur16e";
  config.robot.base_link = "shoulder_link";
  EXPECT_EQ(rosBaseFrameName(loadHapticRobotModel(config.robot)), "shoulder_link");
}

TEST(HapticRobotModel, LinksAndFileFromTheConfig) {
  Ros2DeviceConfig config;
  config.robot.flange_link = "wrist_3_link";
  EXPECT_EQ(loadHapticRobotModel(config.robot).getTipLink(), "wrist_3_link");
  config.robot.flange_link = "no_such_link";
  EXPECT_THROW(loadHapticRobotModel(config.robot), ModelError);
  config = Ros2DeviceConfig{};
  config.robot.model = "/nonexistent/robot.urdf";
  EXPECT_NE(thrown<ModelError>([&] {
              loadHapticRobotModel(config.robot);
            }).find("/nonexistent/robot.urdf"),
            std::string::npos);
}

// ---- The robot description ------------------------------------------------------------------

urdf::ModelInterfaceSharedPtr parse(const std::string& text) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model) throw std::runtime_error("urdfdom refused the text");
  return model;
}

void expectScaled(const urdf::Vector3& original, const urdf::Vector3& scaled, double s,
                  const std::string& what) {
  EXPECT_EQ(scaled.x, s * original.x) << what;
  EXPECT_EQ(scaled.y, s * original.y) << what;
  EXPECT_EQ(scaled.z, s * original.z) << what;
}

void expectGeometryScaled(const urdf::GeometrySharedPtr& a, const urdf::GeometrySharedPtr& b,
                          double s, const std::string& what) {
  ASSERT_EQ(a->type, b->type) << what;
  switch (a->type) {
    case urdf::Geometry::BOX:
      expectScaled(static_cast<urdf::Box&>(*a).dim, static_cast<urdf::Box&>(*b).dim, s, what);
      break;
    case urdf::Geometry::CYLINDER:
      EXPECT_EQ(static_cast<urdf::Cylinder&>(*b).radius,
                s * static_cast<urdf::Cylinder&>(*a).radius)
          << what;
      EXPECT_EQ(static_cast<urdf::Cylinder&>(*b).length,
                s * static_cast<urdf::Cylinder&>(*a).length)
          << what;
      break;
    case urdf::Geometry::SPHERE:
      EXPECT_EQ(static_cast<urdf::Sphere&>(*b).radius, s * static_cast<urdf::Sphere&>(*a).radius)
          << what;
      break;
    case urdf::Geometry::MESH:
      expectScaled(static_cast<urdf::Mesh&>(*a).scale, static_cast<urdf::Mesh&>(*b).scale, s, what);
      EXPECT_EQ(static_cast<urdf::Mesh&>(*b).filename, static_cast<urdf::Mesh&>(*a).filename);
      break;
  }
}

// Every length of `scaled` is `s` times the one of `original` (exactly: printed with 17
// digits), every angle and name kept.
void expectDescriptionScaled(const std::string& original_text, double s) {
  const urdf::ModelInterfaceSharedPtr original = parse(original_text);
  const urdf::ModelInterfaceSharedPtr scaled = parse(makeRobotDescription(original_text, s));
  ASSERT_EQ(scaled->joints_.size(), original->joints_.size());
  ASSERT_EQ(scaled->links_.size(), original->links_.size());
  for (const auto& [name, joint] : original->joints_) {
    const urdf::JointSharedPtr other = scaled->joints_.at(name);
    const urdf::Pose& a = joint->parent_to_joint_origin_transform;
    const urdf::Pose& b = other->parent_to_joint_origin_transform;
    expectScaled(a.position, b.position, s, "joint " + name);
    EXPECT_EQ(b.rotation.x, a.rotation.x);
    EXPECT_EQ(b.rotation.w, a.rotation.w);
    if (joint->type == urdf::Joint::PRISMATIC) {
      EXPECT_EQ(other->limits->upper, s * joint->limits->upper) << name;
    } else if (joint->limits) {
      EXPECT_EQ(other->limits->upper, joint->limits->upper) << name;
    }
  }
  int visuals = 0;
  for (const auto& [name, link] : original->links_) {
    const urdf::LinkSharedPtr other = scaled->links_.at(name);
    ASSERT_EQ(other->visual_array.size(), link->visual_array.size()) << name;
    for (std::size_t i = 0; i < link->visual_array.size(); ++i, ++visuals) {
      expectScaled(link->visual_array[i]->origin.position, other->visual_array[i]->origin.position,
                   s, "visual of " + name);
      expectGeometryScaled(link->visual_array[i]->geometry, other->visual_array[i]->geometry, s,
                           "visual of " + name);
    }
    ASSERT_EQ(other->collision_array.size(), link->collision_array.size()) << name;
    for (std::size_t i = 0; i < link->collision_array.size(); ++i) {
      expectScaled(link->collision_array[i]->origin.position,
                   other->collision_array[i]->origin.position, s, "collision of " + name);
      expectGeometryScaled(link->collision_array[i]->geometry, other->collision_array[i]->geometry,
                           s, "collision of " + name);
    }
  }
  EXPECT_GT(visuals, 0);
}

TEST(Ros2RobotDescription, ScaleOneIsTheTextItself) {
  const std::string urdf = getBuiltinModel("ur16e").urdf;
  EXPECT_EQ(makeRobotDescription(urdf, 1.0), urdf);
}

TEST(Ros2RobotDescription, EveryBuiltinModelScales) {
  for (const std::string& name : listBuiltinModels()) {
    SCOPED_TRACE(name);
    expectDescriptionScaled(getBuiltinModel(name).urdf, 0.1);
    expectDescriptionScaled(getBuiltinModel(name).urdf, 2.5);
  }
}

TEST(Ros2RobotDescription, PrimitivesAndPrismaticLimits) {
  const std::string urdf = R"(<robot name="r">
  <link name="a"><visual><origin xyz="0.1 0.2 0.3" rpy="0.5 0 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></visual>
    <collision><origin xyz="1 2 3"/><geometry><sphere radius="0.25"/></geometry></collision></link>
  <joint name="j" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="0 0 1.5"/>
    <axis xyz="0 0 1"/><limit lower="-0.2" upper="0.7" effort="10" velocity="0.5"/></joint>
  <link name="b"><visual><geometry><mesh filename="x.stl"/></geometry></visual>
    <visual><geometry><mesh filename="y.stl" scale="1 2 3"/></geometry></visual>
    <visual><geometry><box size="1 2 3"/></geometry></visual></link>
</robot>)";
  expectDescriptionScaled(urdf, 0.3);
  const urdf::ModelInterfaceSharedPtr scaled = parse(makeRobotDescription(urdf, 0.3));
  EXPECT_EQ(scaled->joints_.at("j")->limits->lower, 0.3 * -0.2);
  EXPECT_EQ(scaled->joints_.at("j")->limits->velocity, 0.3 * 0.5);
  EXPECT_EQ(scaled->joints_.at("j")->limits->effort, 10.0);
}

// Every mesh filename of a description, in order.
std::vector<std::string> meshFilenames(const std::string& urdf_text) {
  std::vector<std::string> out;
  const urdf::ModelInterfaceSharedPtr model = parse(urdf_text);
  for (const auto& [name, link] : model->links_) {
    for (const auto& visual : link->visual_array) {
      if (const auto* mesh = dynamic_cast<const urdf::Mesh*>(visual->geometry.get())) {
        out.push_back(mesh->filename);
      }
    }
    for (const auto& collision : link->collision_array) {
      if (const auto* mesh = dynamic_cast<const urdf::Mesh*>(collision->geometry.get())) {
        out.push_back(mesh->filename);
      }
    }
  }
  return out;
}

// RViz2 resolves package:// and file:// URIs only, never a path relative to the URDF it never
// read: the built-in Panda's relative meshes become absolute file:// URIs of existing files.
TEST(Ros2RobotDescription, MeshPathsBecomeAbsoluteFileUris) {
  const VisualOptions meshes{"", defaultMeshSearchPath()};
  for (double scale : {1.0, 2.5}) {
    const RobotDescription d = makeRobotDescription(getBuiltinModel("panda").urdf, scale, meshes);
    EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
    const std::vector<std::string> files = meshFilenames(d.urdf);
    ASSERT_FALSE(files.empty());
    for (const std::string& uri : files) {
      ASSERT_EQ(uri.rfind("file:///", 0), 0u) << uri;
      EXPECT_TRUE(std::filesystem::is_regular_file(uri.substr(7))) << uri;
    }
  }
}

TEST(Ros2RobotDescription, UrisAreKeptAndAMeshNotFoundIsNamed) {
  const std::string urdf = R"(<robot name="r">
  <link name="a"><visual><geometry><mesh filename="package://pkg/meshes/a.stl"/></geometry></visual>
    <visual><geometry><mesh filename="https://example.org/b.stl"/></geometry></visual>
    <collision><geometry><mesh filename="no/such/mesh.stl"/></geometry></collision></link>
</robot>)";
  const RobotDescription d = makeRobotDescription(urdf, 1.0, VisualOptions{"", {}});
  EXPECT_EQ(d.urdf, urdf);  // nothing rewritten, nothing scaled: the text itself
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_NE(d.warnings[0].find("'no/such/mesh.stl' of link 'a' (collision)"), std::string::npos)
      << d.warnings[0];
  const RobotDescription scaled = makeRobotDescription(urdf, 2.0, VisualOptions{"", {}});
  EXPECT_EQ(meshFilenames(scaled.urdf),
            (std::vector<std::string>{"package://pkg/meshes/a.stl", "https://example.org/b.stl",
                                      "no/such/mesh.stl"}));
}

TEST(Ros2RobotDescription, RefusesNonUrdfAndBadScales) {
  EXPECT_THROW(makeRobotDescription("<robot", 2.0), ModelError);
  const std::string urdf = getBuiltinModel("scara").urdf;
  EXPECT_THROW(makeRobotDescription(urdf, 0.0), std::invalid_argument);
  EXPECT_THROW(makeRobotDescription(urdf, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace haptictwin
