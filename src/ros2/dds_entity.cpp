#include "dds_entity.hpp"

#include <cstdlib>
#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::detail {
namespace {

// Longest a reliable writer blocks in dds_write when a reader's history is full: with keep-last
// history it never is, so this bounds only a pathological case.
constexpr dds_duration_t kMaxBlockingTime = DDS_MSECS(10);

dds_qos_t* makeQos(const DdsQos& qos) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q,
                       qos.reliability == Ros2Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                                     : DDS_RELIABILITY_BEST_EFFORT,
                       kMaxBlockingTime);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, qos.depth);
  dds_qset_durability(
      q, qos.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  return q;
}

}  // namespace

std::string cycloneUri() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return uri == nullptr ? std::string("unset") : quoteInput(uri);
}

dds_entity_t checkDdsEntity(dds_entity_t result, const std::string& what) {
  if (result <= 0) {
    throw std::runtime_error(what + ": " + dds_strretcode(result) + " (Cyclone DDS)");
  }
  return result;
}

void checkDds(dds_return_t rc, const std::string& what) {
  if (rc != DDS_RETCODE_OK) {
    throw std::runtime_error(what + ": " + dds_strretcode(rc) + " (Cyclone DDS)");
  }
}

namespace {

using CreateEndpoint = dds_entity_t (*)(dds_entity_t, dds_entity_t, const dds_qos_t*,
                                        const dds_listener_t*);

dds_entity_t createEndpoint(CreateEndpoint create, dds_entity_t participant, dds_entity_t topic,
                            const DdsQos& qos, const std::string& what) {
  dds_qos_t* q = makeQos(qos);
  const dds_entity_t endpoint = create(participant, topic, q, nullptr);
  dds_delete_qos(q);
  return checkDdsEntity(endpoint, what);
}

}  // namespace

dds_entity_t createReader(dds_entity_t participant, dds_entity_t topic, const DdsQos& qos,
                          const std::string& what) {
  return createEndpoint(dds_create_reader, participant, topic, qos, what);
}

dds_entity_t createWriter(dds_entity_t participant, dds_entity_t topic, const DdsQos& qos,
                          const std::string& what) {
  return createEndpoint(dds_create_writer, participant, topic, qos, what);
}

}  // namespace haptictwin::detail
