// Which engine a twin runs on, with that engine's own settings: what Twin's constructor takes.
#pragma once

#include <memory>
#include <string>

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"

namespace haptictwin {

enum class EngineKind {
  kSimbody,    ///< the product engine (Simbody), the default
  kReference,  ///< the paper's Algorithm 1 on KDL, for comparison
};

/// Every engine kind, in the order --help lists them: what parseEngineKind() and the --engine
/// option accept is built from this list (a new kind is added here, in toString and makeEngine).
inline constexpr EngineKind kEngineKinds[] = {EngineKind::kSimbody, EngineKind::kReference};

/// Returns "simbody" or "reference"; parseEngineKind() is its inverse (throws
/// std::invalid_argument naming the known kinds).
const char* toString(EngineKind kind);
EngineKind parseEngineKind(const std::string& name);

struct EngineOptions {
  /// Implicit, so that an EngineKind alone means that engine with its default settings.
  EngineOptions(
      EngineKind engine_kind = EngineKind::kSimbody)  // NOLINT(google-explicit-constructor)
      : kind(engine_kind) {}

  EngineKind kind;
  /// Used by the Simbody engine only.
  SimbodySolverOptions simbody;
  /// The scene the twin touches and the contact law (docs/contact.md); null: free space. The
  /// Simbody engine only: makeEngine refuses it for the reference engine (ParameterError).
  std::shared_ptr<const ContactModel> contact;
};

/// Creates the engine `options` names. Throws std::invalid_argument for a null model,
/// ParameterError for invalid parameters or settings (makeSimbodyEngine, makeReferenceEngine), or
/// a contact model on an engine that does not model contact.
std::unique_ptr<Engine> makeEngine(std::shared_ptr<const RobotModel> model,
                                   const TwinParameters& params, const EngineOptions& options);

}  // namespace haptictwin
