#include "haptictwin/node/link_report.hpp"

#include <string>

#include "haptictwin/io/json.hpp"

namespace haptictwin {

namespace {

// {"name": count, ...} for the non-zero counts; name(k) names index k.
template <class Counts, class Name>
Json nonZeroJson(const Counts& counts, Name name) {
  Json j = Json::object();
  for (std::size_t k = 1; k < counts.size(); ++k) {
    if (counts[k] != 0) j[name(k)] = counts[k];
  }
  return j;
}

}  // namespace

void printRejects(std::ostream& out, const LinkRejectCounts& rejects) {
  bool first = true;
  for (std::size_t k = 1; k < kNumLinkRejects; ++k) {
    const std::uint64_t n = rejects.by_reason[k];
    if (n == 0) continue;
    out << (first ? "" : ", ") << n << " " << toString(static_cast<LinkReject>(k));
    first = false;
    if (static_cast<LinkReject>(k) != LinkReject::kMalformed) continue;
    bool first_status = true;
    for (std::size_t s = 1; s < kNumDecodeStatuses; ++s) {
      if (rejects.malformed_by_status[s] == 0) continue;
      out << (first_status ? " (" : ", ") << rejects.malformed_by_status[s] << " "
          << toString(static_cast<DecodeStatus>(s));
      first_status = false;
    }
    if (!first_status) out << ")";
  }
  if (first) out << "none";
}

void printRefusals(std::ostream& out,
                   const std::array<std::uint64_t, kMaxRefuseReason + 1>& refusals) {
  bool first = true;
  for (std::size_t k = 1; k < refusals.size(); ++k) {
    if (refusals[k] == 0) continue;
    out << (first ? "" : ", ") << refusals[k] << " " << toString(static_cast<RefuseReason>(k));
    first = false;
  }
  if (first) out << "none";
}

Json rejectsJson(const LinkRejectCounts& rejects) {
  return nonZeroJson(rejects.by_reason,
                     [](std::size_t k) { return toString(static_cast<LinkReject>(k)); });
}

Json malformedJson(const LinkRejectCounts& rejects) {
  return nonZeroJson(rejects.malformed_by_status,
                     [](std::size_t k) { return toString(static_cast<DecodeStatus>(k)); });
}

Json refusalsJson(const std::array<std::uint64_t, kMaxRefuseReason + 1>& refusals) {
  return nonZeroJson(refusals,
                     [](std::size_t k) { return toString(static_cast<RefuseReason>(k)); });
}

}  // namespace haptictwin
