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
