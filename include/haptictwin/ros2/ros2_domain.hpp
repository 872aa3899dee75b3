// The DDS domain of the ROS 2 device, chosen as ROS 2 chooses it: ROS_DOMAIN_ID from the
// environment, 0 when unset.
#pragma once

namespace haptictwin {

/// Largest DDS domain ROS 2 accepts (ROS_DOMAIN_ID).
inline constexpr int kMaxRos2DomainId = 232;

/// `configured` when it is a domain (0..kMaxRos2DomainId); when -1, ROS_DOMAIN_ID's value
/// `env_value` (null or empty: unset -> 0). Throws std::invalid_argument for any other
/// `configured`, before env_value is read: "domain_id N is not a DDS domain: give 0 to 232, or -1
/// for ROS_DOMAIN_ID" (domain_id: the field of Ros2DeviceConfig and JointTrajectoryPublishConfig);
/// and one naming ROS_DOMAIN_ID and its value unless that is an integer in 0..kMaxRos2DomainId.
int resolveRos2DomainId(int configured, const char* env_value);

/// resolveRos2DomainId(configured, getenv("ROS_DOMAIN_ID")).
int resolveRos2DomainId(int configured);

}  // namespace haptictwin
