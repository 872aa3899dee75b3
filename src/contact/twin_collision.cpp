#include "haptictwin/contact/twin_collision.hpp"

#include <map>
#include <set>

#include "haptictwin/errors.hpp"
#include "haptictwin/io/closest_names.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "urdf_collision.hpp"
#include "urdf_parse.hpp"

namespace haptictwin {

std::vector<CollisionShape> loadTwinCollision(const RobotModel& model, const std::string& urdf_text,
                                              const std::string& source,
                                              const std::vector<std::string>& links,
                                              double resolution_m,
                                              const VisualOptions& mesh_lookup) {
  const std::string file = shownPath(source);
  const detail::ParsedUrdf parsed = detail::parseUrdf(urdf_text, file);
  const urdf::ModelInterface& urdf = *parsed.model;
  const detail::UrdfGeometryLines lines = detail::indexGeometryLines(urdf_text);
  const double scale = model.getScale();
  // The bodies exactly as the visuals are attached (lengths scaled).
  const std::vector<LinkPlacement> placements = placeUrdfLinks(model, urdf_text, scale);

  std::vector<std::string> known;
  for (const auto& [name, link] : urdf.links_) known.push_back(name);
  std::set<std::string> wanted;
  for (const std::string& name : links) {
    if (!urdf.getLink(name)) {
      throw ModelError(file + ": --contact-links names link " + quoteInput(name) +
                       ", which is not in the URDF" + knownAndClosest(name, known, "its links"));
    }
    const urdf::LinkConstSharedPtr link = urdf.getLink(name);
    if (detail::collisionsOf(*link).empty()) {
      const auto line = parsed.index.link_line.find(name);
      throw ModelError(file +
                       (line == parsed.index.link_line.end() ? std::string()
                                                             : ":" + std::to_string(line->second)) +
                       ": link " + quoteInput(name) +
                       " is named in --contact-links but has no <collision> (give it one, or "
                       "leave it out)");
    }
    wanted.insert(name);
  }

  std::vector<CollisionShape> out;
  std::size_t total_triangles = 0;
  for (const LinkPlacement& placement : placements) {
    if (!wanted.empty() && !wanted.count(placement.link)) continue;
    const urdf::LinkConstSharedPtr link = urdf.getLink(placement.link);
    if (!link) continue;
    const std::vector<urdf::CollisionSharedPtr> collisions = detail::collisionsOf(*link);
    const auto cl = lines.collision.find(placement.link);
    for (std::size_t i = 0; i < collisions.size(); ++i) {
      const bool has_line = cl != lines.collision.end() && i < cl->second.size();
      const auto link_line = parsed.index.link_line.find(placement.link);
      const std::string where = file + (has_line ? ":" + std::to_string(cl->second[i])
                                                 : (link_line == parsed.index.link_line.end()
                                                        ? std::string()
                                                        : ":" + std::to_string(link_line->second)));
      const std::string label = where + ": link " + quoteInput(placement.link) +
                                (collisions.size() > 1 ? " <collision> " + std::to_string(i) : "");
      CollisionShape shape =
          detail::makeCollisionShape(*collisions[i], placement.link, where, label, placement.X_BL,
                                     scale, resolution_m, mesh_lookup, nullptr);
      shape.body = placement.body;
      detail::countTriangles(total_triangles, shape, label, "the twin's");
      out.push_back(std::move(shape));
    }
  }
  return out;
}

}  // namespace haptictwin
