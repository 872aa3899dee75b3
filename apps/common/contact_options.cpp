#include "contact_options.hpp"

#include <algorithm>

#include "haptictwin/contact/scene.hpp"
#include "haptictwin/contact/twin_collision.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::app {
namespace {

// The contact law's parameters, each named by its option; units and defaults are
// ContactParameters' own (contact_parameters.hpp).
const OptionTable<ContactParameters>& contactParameterTable() {
  using P = ContactParameters;
  static const OptionTable<P> table = {
      numberEntry<P>("contact-stiffness", HT_MEMBER(P, stiffness_Npm3), "N/m^3",
                     "elastic-foundation stiffness: contact pressure per metre of penetration"),
      numberEntry<P>("contact-dissipation", HT_MEMBER(P, dissipation_spm), "s/m",
                     "Hunt-Crossley dissipation c: a face of area a pressed in by d pushes with "
                     "k a d (1 + c ddot), ddot the penetration rate in m/s"),
      numberEntry<P>("contact-mu-static", HT_MEMBER(P, mu_static), kDimensionless,
                     "static Coulomb friction coefficient (dimensionless)"),
      numberEntry<P>("contact-mu-dynamic", HT_MEMBER(P, mu_dynamic), kDimensionless,
                     "dynamic (sliding) Coulomb friction coefficient (dimensionless), at most "
                     "--contact-mu-static"),
      numberEntry<P>(
          "contact-mu-viscous", HT_MEMBER(P, mu_viscous_spm), "s/m",
          "viscous friction coefficient: friction mu-viscous v per unit normal force at slip "
          "speed v, added to the Coulomb friction"),
      numberEntry<P>(
          "contact-transition-velocity", HT_MEMBER(P, transition_velocity_mps), "m/s",
          "slip speed at which friction reaches mu-static (Simbody's regularised Coulomb law: "
          "rising smoothly from 0 below it, falling to mu-dynamic by 3 times it)"),
      numberEntry<P>("contact-mesh-resolution", HT_MEMBER(P, mesh_resolution_m), "m",
                     "longest triangle edge of the contact meshes, in R: the scene's and the "
                     "scaled twin's"),
      flagEntry<P>("self-collision", HT_MEMBER(P, self_collision),
                   "contact between the twin's own bodies two or more joints apart (needs no "
                   "--scene)"),
  };
  return table;
}

}  // namespace

const OptionTable<ContactOptions>& contactOptionTable() {
  using C = ContactOptions;
  static const OptionTable<C> table = [] {
    const OptionTable<C> files = {
        pathOrNameEntry<C>("scene", HT_MEMBER(C, scene),
                           "robot-less URDF of the work cell the twin touches (docs/contact.md); "
                           "default: none, free space"),
        pathOrNameEntry<C>("contact-links", HT_MEMBER(C, links),
                           "the twin's links that collide, comma separated; default: every link "
                           "with <collision> geometry"),
    };
    OptionTable<C> all = concat(files, project(contactParameterTable(), &C::params));
    for (OptionEntry<C>& e : all) {  // each setter records that its key was given
      e.set = [set = e.set, key = e.key](C& o, const std::string& text) {
        set(o, text);
        if (std::find(o.given.begin(), o.given.end(), key) == o.given.end()) {
          o.given.push_back(key);
        }
      };
    }
    return all;
  }();
  return table;
}

void markGivenContactOptions(const boost::program_options::variables_map& vm, ContactOptions& o) {
  o.given.clear();
  for (const OptionEntry<ContactOptions>& e : contactOptionTable()) {
    if (vm.count(e.key) != 0 && !vm[e.key].defaulted()) o.given.push_back(e.key);
  }
}

void checkContactOptions(const ContactOptions& o, const std::string& prefix) {
  if (!o.enabled()) {
    if (!o.given.empty()) {  // given, whatever the value: typed with its default value too
      throw ParameterError(prefix + o.given.front() + " needs " + prefix + "scene FILE (or " +
                           prefix + "self-collision): without either the twin touches nothing");
    }
    return;
  }
  const ParameterNamer option = optionNamer(contactParameterTable());
  o.params.validate([&](const std::string& field) {
    const std::string named = option(field);
    return named.compare(0, 2, "--") == 0 ? prefix + named.substr(2) : named;
  });
}

std::vector<std::string> contactLinkList(const std::string& text) {
  return splitList(text);
}

Scene loadContactScene(const ContactOptions& o) {
  VisualOptions scene_meshes;
  scene_meshes.urdf_dir = urdfDirOf(o.scene);
  scene_meshes.search_path = defaultMeshSearchPath();
  return loadScene(o.scene, o.params.mesh_resolution_m, scene_meshes);
}

std::shared_ptr<const ContactModel> makeContactModel(
    const ContactOptions& o, const RobotModel& model, const std::string& urdf_text,
    const std::string& urdf_source, const VisualOptions& model_meshes, const std::string& prefix) {
  checkContactOptions(o, prefix);
  if (!o.enabled()) return nullptr;
  auto contact = std::make_shared<ContactModel>();
  contact->params = o.params;
  const double resolution_m = o.params.mesh_resolution_m;
  if (!o.scene.empty()) contact->scene = loadContactScene(o);
  contact->twin_shapes = loadTwinCollision(model, urdf_text, urdf_source, contactLinkList(o.links),
                                           resolution_m, model_meshes);
  // Shapes on the fixed base never touch the scene (they share its clique): without one on a
  // moving body the twin would pass through every obstacle while the outputs record the scene.
  const bool moving = std::any_of(contact->twin_shapes.begin(), contact->twin_shapes.end(),
                                  [](const CollisionShape& shape) { return shape.body >= 0; });
  if (!moving) {
    throw ParameterError(
        shownPath(urdf_source) + ": no link of the twin that moves has <collision> geometry" +
        (o.links.empty() ? std::string() : " among " + prefix + "contact-links " + o.links) +
        ", so nothing of it could touch " +
        (o.scene.empty() ? std::string("itself (--self-collision)")
                         : "the scene " + shownPath(o.scene)) +
        ": add <collision> elements to the robot's links or name links that have them");
  }
  return contact;
}

}  // namespace haptictwin::app
