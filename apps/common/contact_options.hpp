// The twin's contact with its work cell (docs/contact.md): the scene file, which of the twin's
// links collide and the contact law's parameters, as options of every tool that builds a twin
// (TwinOptions::contact; one table: contactOptionTable()).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "haptictwin/contact/contact_model.hpp"
#include "haptictwin/model/robot_model.hpp"
#include "option_table.hpp"

namespace haptictwin::app {

struct ContactOptions {
  /// --scene: the robot-less URDF of the cell ("" : no scene, free space).
  std::string scene;
  /// --contact-links: the twin's links that collide, comma separated ("": every link with
  /// <collision> geometry).
  std::string links;
  /// --contact-stiffness ... --contact-mesh-resolution, --self-collision.
  ContactParameters params;
  /// The keys of contactOptionTable() the user gave (on the command line, in a --config file or
  /// a scenario, as a manifest key), in the order given, each once, whatever their value: a
  /// contact option typed with its default value is given too. Recorded by the table's setters
  /// (a manifest key); on a command line markGivenContactOptions() replaces it from the
  /// variables_map, since Boost also sets the defaulted values.
  std::vector<std::string> given;

  /// Whether the twin gets a ContactModel: a scene, or self-collision.
  bool enabled() const { return !scene.empty() || params.self_collision; }
};

/// --scene, --contact-links, --contact-stiffness (N/m^3), --contact-dissipation (s/m),
/// --contact-mu-static, --contact-mu-dynamic (-), --contact-mu-viscous (s/m),
/// --contact-transition-velocity (m/s), --contact-mesh-resolution (m, in R),
/// --self-collision. Defaults are ContactParameters' own.
const OptionTable<ContactOptions>& contactOptionTable();

/// o.given = the keys of contactOptionTable() that `vm` holds and not as their default (typed
/// on the command line, or in a config file or scenario), in table order. Every tool that builds
/// a twin from its command line calls it after parseAppOptions().
void markGivenContactOptions(const boost::program_options::variables_map& vm, ContactOptions& o);

/// Throws ParameterError "--contact-stiffness needs --scene FILE (or --self-collision): without
/// either the twin touches nothing" for the first contact option given (o.given, whatever its
/// value) without a scene and without self-collision (`prefix` "--" on a command line, "" for a
/// manifest's keys), and validates the parameters naming the options.
void checkContactOptions(const ContactOptions& o, const std::string& prefix = "--");

/// "a,b c" -> {"a", "b", "c"}.
std::vector<std::string> contactLinkList(const std::string& text);

/// The scene file `o.scene` (non-empty), its meshes looked up in its directory, then
/// defaultMeshSearchPath(), at o.params.mesh_resolution_m. Throws ModelError (loadScene).
Scene loadContactScene(const ContactOptions& o);

/// The contact model `o` describes for `model` (whose URDF text `urdf_text` was read from
/// `urdf_source`, its meshes looked up with `model_meshes`): the scene (its meshes looked up in
/// its directory, then defaultMeshSearchPath()) and the twin's collision shapes at the
/// resolution times the model's scale. Null when !o.enabled(). Throws ModelError from the
/// loaders (naming file and line), ParameterError for the parameters.
std::shared_ptr<const ContactModel> makeContactModel(const ContactOptions& o,
                                                     const RobotModel& model,
                                                     const std::string& urdf_text,
                                                     const std::string& urdf_source,
                                                     const VisualOptions& model_meshes,
                                                     const std::string& prefix = "--");

}  // namespace haptictwin::app
