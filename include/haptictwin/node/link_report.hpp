// The link's reject counters as people and tools read them: the node's summary and sidecar and
// haptictwin-device-sim's summary line print them the same way (docs/protocol.md lists the
// reasons).
#pragma once

#include <ostream>

#include "haptictwin/io/json.hpp"
#include "haptictwin/node/link_session.hpp"

namespace haptictwin {

/// "12 foreign source, 3 wrong session (4 malformed: 3 wrong size, 1 bad magic)": every reason
/// with a non-zero count, the malformed ones by DecodeStatus; "none" if nothing was rejected.
void printRejects(std::ostream& out, const LinkRejectCounts& rejects);

/// "3 busy: bound to another node, 1 unknown session": refusals by RefuseReason (non-zero ones);
/// "none" if there were none.
void printRefusals(std::ostream& out,
                   const std::array<std::uint64_t, kMaxRefuseReason + 1>& refusals);

/// {"foreign source": 12, "wrong session": 3, ...}: the non-zero reasons, named as toString().
Json rejectsJson(const LinkRejectCounts& rejects);

/// {"wrong size": 3, ...}: the malformed datagrams by DecodeStatus (non-zero ones).
Json malformedJson(const LinkRejectCounts& rejects);

/// {"busy": 1, ...}: refusals by RefuseReason (non-zero ones).
Json refusalsJson(const std::array<std::uint64_t, kMaxRefuseReason + 1>& refusals);

}  // namespace haptictwin
