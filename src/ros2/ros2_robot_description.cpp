#include "haptictwin/ros2/ros2_robot_description.hpp"

#include <tinyxml.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "haptictwin/errors.hpp"
#include "urdf_parse.hpp"

namespace haptictwin {
namespace {

constexpr const char* kSource = "the twin's robot description";

// Every number of a whitespace-separated list multiplied by `scale`, printed so that it reads
// back as exactly the scaled double ("%.17g").
std::string scaleList(const char* text, double scale) {
  std::istringstream in(text);
  std::string out, item;
  while (in >> item) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.17g", scale * std::stod(item));
    out += (out.empty() ? "" : " ") + std::string(buffer);
  }
  return out;
}

void scaleAttribute(TiXmlElement* element, const char* name, double scale) {
  if (element == nullptr) return;
  if (const char* value = element->Attribute(name)) {
    element->SetAttribute(name, scaleList(value, scale));
  }
}

void scaleOrigin(TiXmlElement* parent, double scale) {
  if (parent == nullptr) return;
  scaleAttribute(parent->FirstChildElement("origin"), "xyz", scale);
}

void scaleGeometry(TiXmlElement* geometry, double scale) {
  if (geometry == nullptr) return;
  scaleAttribute(geometry->FirstChildElement("box"), "size", scale);
  for (const char* shape : {"cylinder", "sphere"}) {
    TiXmlElement* e = geometry->FirstChildElement(shape);
    scaleAttribute(e, "radius", scale);
    scaleAttribute(e, "length", scale);
  }
  if (TiXmlElement* mesh = geometry->FirstChildElement("mesh")) {
    if (mesh->Attribute("scale") == nullptr) mesh->SetAttribute("scale", "1 1 1");
    scaleAttribute(mesh, "scale", scale);
  }
}

bool hasScheme(const std::string& uri, const char* scheme) {
  const size_t n = std::strlen(scheme);
  if (uri.size() < n) return false;
  for (size_t i = 0; i < n; ++i) {
    if (std::tolower(static_cast<unsigned char>(uri[i])) != scheme[i]) return false;
  }
  return true;
}

// A URI RViz2's resource retriever reads as it is.
bool isPortableUri(const std::string& uri) {
  for (const char* scheme : {"package://", "file://", "http://", "https://"}) {
    if (hasScheme(uri, scheme)) return true;
  }
  return false;
}

// Every mesh filename of `robot` that is a path rewritten to the file:// URI of the file it
// names. Returns whether one was.
bool makeMeshUrisAbsolute(TiXmlElement* robot, const VisualOptions& meshes,
                          std::vector<std::string>& warnings) {
  bool changed = false;
  for (TiXmlElement* link = robot->FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    for (const char* part : {"visual", "collision"}) {
      for (TiXmlElement* e = link->FirstChildElement(part); e != nullptr;
           e = e->NextSiblingElement(part)) {
        TiXmlElement* geometry = e->FirstChildElement("geometry");
        TiXmlElement* mesh = geometry ? geometry->FirstChildElement("mesh") : nullptr;
        const char* filename = mesh ? mesh->Attribute("filename") : nullptr;
        if (filename == nullptr || isPortableUri(filename)) continue;
        const std::string path = resolveMeshFile(filename, meshes);
        if (path.empty()) {
          warnings.push_back(std::string(kSource) + ": the mesh '" + filename + "' of link '" +
                             link->Attribute("name") + "' (" + part +
                             ") is no file (give its directory with --mesh-path); a viewer "
                             "will not find it either");
          continue;
        }
        std::error_code ec;
        const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
        mesh->SetAttribute("filename",
                           "file://" + (ec ? path : absolute.lexically_normal().string()));
        changed = true;
      }
    }
  }
  return changed;
}

TiXmlElement* parseRobot(TiXmlDocument& doc, const std::string& urdf_text) {
  doc.Parse(urdf_text.c_str());
  TiXmlElement* robot = doc.RootElement();
  if (doc.Error() || robot == nullptr) {
    throw ModelError(std::string(kSource) + ": " + doc.ErrorDesc());
  }
  return robot;
}

void checkScale(double scale) {
  if (!std::isfinite(scale) || scale <= 0.0) {
    throw std::invalid_argument("robot description: the scale " + std::to_string(scale) +
                                " must be finite and > 0");
  }
}

std::string print(const TiXmlDocument& doc) {
  TiXmlPrinter printer;
  doc.Accept(&printer);
  return printer.CStr();
}

}  // namespace

RobotDescription makeRobotDescription(const std::string& urdf_text, double scale,
                                      const VisualOptions& meshes) {
  RobotDescription d;
  d.urdf = makeRobotDescription(urdf_text, scale);
  TiXmlDocument doc;
  if (makeMeshUrisAbsolute(parseRobot(doc, d.urdf), meshes, d.warnings)) d.urdf = print(doc);
  return d;
}

std::string makeRobotDescription(const std::string& urdf_text, double scale) {
  checkScale(scale);
  detail::parseUrdfText(urdf_text, kSource);  // refuses what is not URDF, as the loader does
  if (scale == 1.0) return urdf_text;
  TiXmlDocument doc;
  TiXmlElement* robot = parseRobot(doc, urdf_text);
  for (TiXmlElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    scaleOrigin(joint, scale);
    const char* type = joint->Attribute("type");
    if (type != nullptr && std::strcmp(type, "prismatic") == 0) {
      // Prismatic limits and speeds are lengths (m, m/s), as the twin's model scales them.
      TiXmlElement* limit = joint->FirstChildElement("limit");
      for (const char* name : {"lower", "upper", "velocity"}) scaleAttribute(limit, name, scale);
    }
  }
  for (TiXmlElement* link = robot->FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    scaleOrigin(link->FirstChildElement("inertial"), scale);
    for (const char* part : {"visual", "collision"}) {
      for (TiXmlElement* e = link->FirstChildElement(part); e != nullptr;
           e = e->NextSiblingElement(part)) {
        scaleOrigin(e, scale);
        scaleGeometry(e->FirstChildElement("geometry"), scale);
      }
    }
  }
  return print(doc);
}

}  // namespace haptictwin
