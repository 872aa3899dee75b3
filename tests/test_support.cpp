#include "test_support.hpp"

#include <tinyxml.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "haptictwin/model/urdf_loader.hpp"

namespace haptictwin::test {
namespace fs = std::filesystem;

std::string modelsDir() {
  return std::string(HAPTICTWIN_SOURCE_DIR) + "/models";
}

std::string sharedDir() {
  const fs::path p = fs::path(HAPTICTWIN_SOURCE_DIR) / ".." / "shared";
  return fs::is_directory(p) ? fs::canonical(p).string() : std::string();
}

std::string testDataPath(const std::string& name) {
  return std::string(HAPTICTWIN_SOURCE_DIR) + "/tests/data/" + name;
}

std::string modelPath(const std::string& name) {
  return modelsDir() + "/" + name + ".urdf";
}

std::vector<std::string> modelNames() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(modelsDir())) {
    if (entry.path().extension() == ".urdf") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<ChainCase> allChains() {
  std::vector<ChainCase> chains;
  for (const std::string& name : modelNames())
    chains.push_back({name, modelPath(name), "", "", 1.0});
  const std::string shared = sharedDir();
  if (!shared.empty()) {
    std::ifstream in(shared + "/urdf-corpus/MANIFEST.tsv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::istringstream f(line);
      std::string file, base, tip, dof, expect;
      std::getline(f, file, '\t');
      std::getline(f, base, '\t');
      std::getline(f, tip, '\t');
      std::getline(f, dof, '\t');
      std::getline(f, expect, '\t');
      if (expect != "ok") continue;
      std::string label = "corpus_" + file.substr(0, file.find('.'));
      chains.push_back({label, shared + "/urdf-corpus/" + file, base, tip, 1.0});
    }
  }
  return chains;
}

RobotModel loadChain(const ChainCase& c) {
  return loadRobotModel(c.path, {c.base, c.tip, c.scale});
}

Eigen::VectorXd randomConfiguration(const RobotModel& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.getNumJoints());
  for (int i = 0; i < model.getNumJoints(); ++i) {
    const Joint& j = model.getJoint(i);
    const double lo = j.getSampleLower(), hi = j.getSampleUpper();
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

Eigen::VectorXd randomUnitBox(Eigen::Index n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

namespace {

Eigen::Vector3d parseVec(const TiXmlElement* e, const char* attr, const Eigen::Vector3d& dflt) {
  if (e == nullptr || e->Attribute(attr) == nullptr) return dflt;
  std::istringstream in(e->Attribute(attr));
  Eigen::Vector3d v;
  in >> v.x() >> v.y() >> v.z();
  if (!in) throw std::runtime_error(std::string("bad vector attribute ") + attr);
  return v;
}

// URDF: rpy are fixed-axis roll about x, then pitch about y, then yaw about z.
Eigen::Matrix3d rpyToRotation(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

struct RawJoint {
  std::string type, parent, child;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
};

}  // namespace

Eigen::Isometry3d referenceFk(const std::string& urdf_path, const std::string& base,
                              const std::string& tip, double scale,
                              const std::vector<std::pair<std::string, double>>& q_by_joint) {
  TiXmlDocument doc;
  if (!doc.LoadFile(urdf_path.c_str())) throw std::runtime_error("cannot parse " + urdf_path);
  std::map<std::string, std::pair<std::string, RawJoint>> by_child;  // child -> (name, joint)
  for (const TiXmlElement* e = doc.RootElement()->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    RawJoint j;
    j.type = e->Attribute("type");
    j.parent = e->FirstChildElement("parent")->Attribute("link");
    j.child = e->FirstChildElement("child")->Attribute("link");
    const TiXmlElement* o = e->FirstChildElement("origin");
    j.origin.linear() = rpyToRotation(parseVec(o, "rpy", Eigen::Vector3d::Zero()));
    j.origin.translation() = scale * parseVec(o, "xyz", Eigen::Vector3d::Zero());
    j.axis = parseVec(e->FirstChildElement("axis"), "xyz", Eigen::Vector3d::UnitX());
    by_child[j.child] = {e->Attribute("name"), j};
  }
  std::map<std::string, double> q(q_by_joint.begin(), q_by_joint.end());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (std::string link = tip; link != base;) {
    auto it = by_child.find(link);
    if (it == by_child.end()) throw std::runtime_error("no path from " + base + " to " + tip);
    const auto& [name, j] = it->second;
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (j.type != "fixed") {
      const double qi = q.at(name);
      const Eigen::Vector3d a = j.axis.normalized();
      if (j.type == "prismatic") {
        motion.translation() = qi * a;
      } else {
        motion.linear() = Eigen::AngleAxisd(qi, a).toRotationMatrix();
      }
    }
    X = j.origin * motion * X;
    link = j.parent;
  }
  return X;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string writeTempFile(const std::string& name, const std::string& text) {
  const fs::path dir =
      fs::temp_directory_path() / ("haptictwin-tests-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

}  // namespace haptictwin::test
