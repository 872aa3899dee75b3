// Internal: Cyclone DDS handles with an owner (deleted with their children when the owner goes),
// the QoS the ROS 2 device uses, and DDS return codes turned into exceptions naming the call.
#pragma once

#include <dds/dds.h>

#include <string>

#include "haptictwin/ros2/ros2_device_config.hpp"

namespace haptictwin::detail {

/// Owns one DDS entity: dds_delete() on destruction (a participant deletes everything in it).
class DdsEntity {
 public:
  DdsEntity() = default;
  explicit DdsEntity(dds_entity_t entity) : entity_(entity) {}
  ~DdsEntity() { reset(); }
  DdsEntity(const DdsEntity&) = delete;
  DdsEntity& operator=(const DdsEntity&) = delete;
  DdsEntity(DdsEntity&& other) noexcept : entity_(other.entity_) { other.entity_ = 0; }
  DdsEntity& operator=(DdsEntity&& other) noexcept {
    if (this != &other) {
      reset();
      entity_ = other.entity_;
      other.entity_ = 0;
    }
    return *this;
  }
  void reset() {
    if (entity_ > 0) dds_delete(entity_);
    entity_ = 0;
  }
  dds_entity_t get() const { return entity_; }

 private:
  dds_entity_t entity_ = 0;
};

/// CYCLONEDDS_URI as error messages show it: quoted (quoteInput), or "unset".
std::string cycloneUri();

/// `result` when > 0; else throws std::runtime_error "<what>: <dds_strretcode>".
dds_entity_t checkDdsEntity(dds_entity_t result, const std::string& what);

/// Throws std::runtime_error "<what>: <dds_strretcode>" unless `rc` is DDS_RETCODE_OK.
void checkDds(dds_return_t rc, const std::string& what);

/// The QoS of one reader or writer: keep-last `depth`, reliability, durability.
struct DdsQos {
  Ros2Reliability reliability = Ros2Reliability::kReliable;
  bool transient_local = false;  ///< late joiners get the last sample (robot_description)
  int depth = 1;
};

/// A reader of `topic` (checkDdsEntity naming `what`).
dds_entity_t createReader(dds_entity_t participant, dds_entity_t topic, const DdsQos& qos,
                          const std::string& what);
/// A writer of `topic` (checkDdsEntity naming `what`).
dds_entity_t createWriter(dds_entity_t participant, dds_entity_t topic, const DdsQos& qos,
                          const std::string& what);

}  // namespace haptictwin::detail
