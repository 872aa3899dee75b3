# The ROS 2 messages on the wire: the IDL in ros2/idl/ (laid out as rosidl_generator_dds_idl does,
# ros2/README.md) compiled to C types and topic descriptors by Cyclone DDS's idlc, into one static
# library (idlc_generate's own target is an INTERFACE library that would compile the generated C
# into every target linking it).
file(GLOB_RECURSE HAPTICTWIN_ROS2_IDL CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/idl/*.idl)
# Final extensibility, as rmw_cyclonedds_cpp's types (plain CDR, XCDR1).
idlc_generate(TARGET haptictwin_ros2_idl
  BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/idl
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl
  DEFAULT_EXTENSIBILITY final
  FILES ${HAPTICTWIN_ROS2_IDL})
add_library(haptictwin_ros2_msgs STATIC)
target_link_libraries(haptictwin_ros2_msgs PRIVATE haptictwin_ros2_idl PUBLIC CycloneDDS::ddsc)
# The generated headers: #include "geometry_msgs/msg/dds_/WrenchStamped_.h".
target_include_directories(haptictwin_ros2_msgs SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(haptictwin_ros2_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The ROS 2 haptic device (include/haptictwin/ros2/, docs/ros2.md): HapticTwin's library plus the
# DDS participant; the message types stay private (callers see only the device's interface).
add_library(haptictwin_ros2 STATIC
  ${CMAKE_SOURCE_DIR}/src/ros2/dds_entity.cpp
  ${CMAKE_SOURCE_DIR}/src/ros2/haptic_robot_kinematics.cpp
  ${CMAKE_SOURCE_DIR}/src/ros2/joint_trajectory_publisher.cpp
  ${CMAKE_SOURCE_DIR}/src/ros2/ros2_device_config.cpp
  ${CMAKE_SOURCE_DIR}/src/ros2/ros2_domain.cpp
  ${CMAKE_SOURCE_DIR}/src/ros2/ros2_haptic_device.cpp
  ${CMAKE_SOURCE_DIR}/src/ros2/ros2_names.cpp
  ${CMAKE_SOURCE_DIR}/src/ros2/ros2_robot_description.cpp
  ${CMAKE_SOURCE_DIR}/src/ros2/twin_viewer_messages.cpp)
target_link_libraries(haptictwin_ros2 PUBLIC haptictwin
  PRIVATE haptictwin_ros2_msgs PkgConfig::URDFDOM PkgConfig::TINYXML)
# The model code's internal URDF parse (src/model/urdf_parse.hpp), shared with the description.
target_include_directories(haptictwin_ros2 PRIVATE ${CMAKE_SOURCE_DIR}/src/model)
target_compile_options(haptictwin_ros2 PRIVATE ${HAPTICTWIN_WARNINGS})
set_target_properties(haptictwin_ros2 PROPERTIES POSITION_INDEPENDENT_CODE ON)
