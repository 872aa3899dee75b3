# Google Benchmark programs (not run by ctest: speed is measured, never asserted).
find_package(benchmark REQUIRED)
add_executable(bench_batch bench_batch.cpp)
target_link_libraries(bench_batch PRIVATE haptictwin_app_common benchmark::benchmark)
target_compile_options(bench_batch PRIVATE ${HAPTICTWIN_WARNINGS})
add_executable(bench_node_jitter bench_node_jitter.cpp)
target_link_libraries(bench_node_jitter PRIVATE haptictwin benchmark::benchmark)
target_compile_options(bench_node_jitter PRIVATE ${HAPTICTWIN_WARNINGS})
# What the protocol's HMAC tag costs per datagram (docs/protocol.md).
add_executable(bench_packet_auth bench_packet_auth.cpp)
target_link_libraries(bench_packet_auth PRIVATE haptictwin benchmark::benchmark)
target_compile_options(bench_packet_auth PRIVATE ${HAPTICTWIN_WARNINGS})

# Per-cycle cost of every engine on every built-in model (docs/performance.md). MuJoCo is the
# yardstick where Debian's libmujoco-dev is installed; its CMake config names a missing qhull
# include directory, so the header and library are found directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
add_executable(bench_engines bench_engines.cpp)
target_link_libraries(bench_engines PRIVATE haptictwin haptictwin_alloc_counter
  benchmark::benchmark)
target_compile_options(bench_engines PRIVATE ${HAPTICTWIN_WARNINGS})
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  message(STATUS "MuJoCo yardstick: ${MUJOCO_LIBRARY}")
  add_library(haptictwin_mujoco_twin STATIC mujoco_twin.cpp)
  target_include_directories(haptictwin_mujoco_twin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
    ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(haptictwin_mujoco_twin PUBLIC haptictwin ${MUJOCO_LIBRARY})
  target_compile_options(haptictwin_mujoco_twin PRIVATE ${HAPTICTWIN_WARNINGS})
  target_link_libraries(bench_engines PRIVATE haptictwin_mujoco_twin)
  target_compile_definitions(bench_engines PRIVATE HAPTICTWIN_HAVE_MUJOCO)
else()
  message(STATUS "MuJoCo yardstick: libmujoco-dev not found, bench_engines runs without it")
endif()

# The ROS 2 link's latency, node against the test peer (a script: cmake --build build --target
# bench_ros2_latency, or bench/bench_ros2_latency.sh; docs/ros2.md "Latency").
if(TARGET haptictwin-node)
  add_custom_target(bench_ros2_latency
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_ros2_latency.sh $<TARGET_FILE_DIR:haptictwin-node>
    DEPENDS haptictwin-node haptictwin-ros2-peer USES_TERMINAL)
endif()

# The cycle under callgrind, stage by stage (bench/profile_cycle.sh; docs/performance.md).
add_executable(haptictwin-profile-cycle profile_cycle.cpp)
target_link_libraries(haptictwin-profile-cycle PRIVATE haptictwin)
target_compile_options(haptictwin-profile-cycle PRIVATE ${HAPTICTWIN_WARNINGS})

# What contact with the 10-obstacle cell costs per cycle (docs/performance.md, "Contact").
add_executable(bench_contact bench_contact.cpp)
target_link_libraries(bench_contact PRIVATE haptictwin haptictwin_alloc_counter
  benchmark::benchmark)
target_compile_options(bench_contact PRIVATE ${HAPTICTWIN_WARNINGS})
target_compile_definitions(bench_contact PRIVATE HAPTICTWIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
