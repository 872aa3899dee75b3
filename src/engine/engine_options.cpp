#include "haptictwin/engine/engine_options.hpp"

#include <stdexcept>

#include "haptictwin/engine/reference_engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {

const char* toString(EngineKind kind) {
  switch (kind) {
    case EngineKind::kSimbody:
      return "simbody";
    case EngineKind::kReference:
      return "reference";
  }
  return "unknown";
}

EngineKind parseEngineKind(const std::string& name) {
  std::string known;
  for (const EngineKind kind : kEngineKinds) {
    if (name == toString(kind)) return kind;
    known += (known.empty() ? "" : ", ") + std::string(toString(kind));
  }
  throw std::invalid_argument("unknown engine " + quoteInput(name) + " (known: " + known + ")");
}

std::unique_ptr<Engine> makeEngine(std::shared_ptr<const RobotModel> model,
                                   const TwinParameters& params, const EngineOptions& options) {
  if (!model) throw std::invalid_argument("makeEngine: model is null");
  switch (options.kind) {
    case EngineKind::kSimbody:
      return makeSimbodyEngine(std::move(model), params, options.simbody, options.contact);
    case EngineKind::kReference:
      if (options.contact) {
        throw ParameterError(
            "--engine reference does not model contact with a scene: use --engine simbody");
      }
      return makeReferenceEngine(std::move(model), params);
  }
  throw std::invalid_argument("unknown engine kind");
}

}  // namespace haptictwin
