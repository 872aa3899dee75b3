// The one JSON style of every file we write (summaries, sidecars, the node's report) and the one
// way we read them: nlohmann-json, keys in insertion order.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

namespace haptictwin {

/// A JSON value whose objects keep their keys in insertion order (the order docs list them).
/// Numbers are written in the shortest form that reads back to the same double; a NaN or an
/// infinity is written as null (docs/csv-schema.md, "JSON format").
using Json = nlohmann::ordered_json;

/// Writes `j` indented by two spaces per level, followed by a newline. Not real-time: building
/// and writing a Json allocates, so nothing on the loop thread writes JSON.
void writeJson(std::ostream& out, const Json& j);

/// `j` on one line without spaces: the browser view's messages (sent many times a second).
std::string toCompactJson(const Json& j);

}  // namespace haptictwin
