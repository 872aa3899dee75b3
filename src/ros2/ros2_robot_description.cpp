#include "haptictwin/ros2/ros2_robot_description.hpp"

#include <tinyxml.h>

#include <cmath>
#include <cstdio>
#include <cstring>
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

}  // namespace

std::string makeRobotDescription(const std::string& urdf_text, double scale) {
  if (!std::isfinite(scale) || scale <= 0.0) {
    throw std::invalid_argument("robot description: the scale " + std::to_string(scale) +
                                " must be finite and > 0");
  }
  detail::parseUrdfText(urdf_text, kSource);  // refuses what is not URDF, as the loader does
  if (scale == 1.0) return urdf_text;
  TiXmlDocument doc;
  doc.Parse(urdf_text.c_str());
  TiXmlElement* robot = doc.RootElement();
  if (doc.Error() || robot == nullptr) {
    throw ModelError(std::string(kSource) + ": " + doc.ErrorDesc());
  }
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
  TiXmlPrinter printer;
  doc.Accept(&printer);
  return printer.CStr();
}

}  // namespace haptictwin
