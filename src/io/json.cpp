#include "haptictwin/io/json.hpp"

namespace haptictwin {

namespace {
// Invalid UTF-8 in a string (a file name, a URDF name) is replaced, never a throw at the end of
// a session.
constexpr auto kInvalidUtf8 = Json::error_handler_t::replace;
}  // namespace

void writeJson(std::ostream& out, const Json& j) {
  out << j.dump(2, ' ', false, kInvalidUtf8) << '\n';
}

std::string toCompactJson(const Json& j) {
  return j.dump(-1, ' ', false, kInvalidUtf8);
}

}  // namespace haptictwin
