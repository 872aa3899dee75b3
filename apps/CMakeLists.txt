find_package(Threads REQUIRED)

# Option handling, the closed-loop runner and the batch jobs shared by the apps.
add_library(haptictwin_app_common STATIC common/app_options.cpp common/closed_loop_app.cpp
  common/batch_job.cpp common/batch_inputs.cpp common/batch_manifest.cpp common/batch_outputs.cpp
  common/batch_merge.cpp common/batch_report.cpp common/batch_run_command.cpp common/contact_options.cpp common/batch_table.cpp common/job_done.cpp
  common/json_file.cpp
  common/command_line.cpp common/key_value_lines.cpp
  common/job_recording.cpp common/job_sidecar.cpp common/job_statistics.cpp
  common/option_ranges.cpp common/option_table.cpp common/option_tables.cpp
  common/option_tables_node.cpp common/run_options.cpp
  common/simulation_options.cpp common/sidecar.cpp common/stop_signals.cpp
  common/sweep_expand.cpp common/sweep_glob.cpp common/sweep_section.cpp common/sweep_template.cpp
  common/view_options.cpp
  common/waypoints.cpp)
target_include_directories(haptictwin_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
# The session loop and the node count the allocations of the thread that steps the twin
# (getThreadAllocationCount): every app counts operator new.
target_link_libraries(haptictwin_app_common PUBLIC haptictwin Boost::program_options
  haptictwin_alloc_counter)
target_compile_options(haptictwin_app_common PRIVATE ${HAPTICTWIN_WARNINGS})

add_executable(haptictwin-run haptictwin-run/main.cpp haptictwin-run/run_outputs.cpp
  haptictwin-run/scripted_session.cpp)
target_link_libraries(haptictwin-run PRIVATE haptictwin_app_common)
target_compile_options(haptictwin-run PRIVATE ${HAPTICTWIN_WARNINGS})

# One closed-loop app per robot model, each with its scenario compiled in.
foreach(robot IN ITEMS excavator scara panda)
  string(SUBSTRING ${robot} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${robot} 1 -1 rest)
  set(symbol "k${first}${rest}Scenario")
  set(scenario_cpp ${CMAKE_BINARY_DIR}/generated/${robot}_scenario.cpp)
  haptictwin_embed_text(${scenario_cpp} ${symbol} ${CMAKE_CURRENT_SOURCE_DIR}/${robot}/${robot}.ini)
  add_executable(haptictwin-${robot} ${robot}/main.cpp ${scenario_cpp})
  target_link_libraries(haptictwin-${robot} PRIVATE haptictwin_app_common)
  target_compile_options(haptictwin-${robot} PRIVATE ${HAPTICTWIN_WARNINGS})
  install(TARGETS haptictwin-${robot} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${robot}/${robot}.ini DESTINATION ${CMAKE_INSTALL_DATADIR}/haptictwin/scenarios)
endforeach()

add_executable(haptictwin-batch haptictwin-batch/main.cpp)
target_link_libraries(haptictwin-batch PRIVATE haptictwin_app_common Threads::Threads)
target_compile_options(haptictwin-batch PRIVATE ${HAPTICTWIN_WARNINGS})

install(TARGETS haptictwin-run haptictwin-batch RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The real-time node and the reference device process of its UDP bridge (docs/node.md). The
# node's ROS 2 device (docs/ros2.md) is a Cyclone DDS participant: the tools share one library.
target_sources(haptictwin_app_common PRIVATE common/node_app.cpp common/node_report.cpp
  common/option_tables_ros2.cpp)
target_link_libraries(haptictwin_app_common PUBLIC haptictwin_ros2)
add_executable(haptictwin-node haptictwin-node/main.cpp)
target_link_libraries(haptictwin-node PRIVATE haptictwin_app_common Threads::Threads)
target_compile_options(haptictwin-node PRIVATE ${HAPTICTWIN_WARNINGS})
add_executable(haptictwin-device-sim haptictwin-device-sim/main.cpp
  haptictwin-device-sim/bridge_loop.cpp haptictwin-device-sim/simulated_robot.cpp
  haptictwin-device-sim/fault_injection.cpp haptictwin-device-sim/device_sim_options.cpp)
target_link_libraries(haptictwin-device-sim PRIVATE haptictwin_app_common)
target_compile_options(haptictwin-device-sim PRIVATE ${HAPTICTWIN_WARNINGS})
install(TARGETS haptictwin-node haptictwin-device-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The robot program of a recorded session and its ROS 2 delivery (docs/program.md).
target_sources(haptictwin_app_common PRIVATE common/program_app.cpp common/program_options.cpp
  common/program_outputs.cpp common/program_sidecar.cpp common/stem_outputs.cpp common/session_model.cpp)
set_source_files_properties(common/program_sidecar.cpp PROPERTIES
  COMPILE_DEFINITIONS HAPTICTWIN_VERSION="${PROJECT_VERSION}")
add_executable(haptictwin-program haptictwin-program/main.cpp)
target_link_libraries(haptictwin-program PRIVATE haptictwin_app_common)
target_compile_options(haptictwin-program PRIVATE ${HAPTICTWIN_WARNINGS})
install(TARGETS haptictwin-program RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The workspace fit check and placement search (docs/fit.md).
target_sources(haptictwin_app_common PRIVATE common/fit_app.cpp common/fit_options.cpp
  common/option_tables_fit.cpp common/node_reach_check.cpp)
add_executable(haptictwin-fit haptictwin-fit/main.cpp)
target_link_libraries(haptictwin-fit PRIVATE haptictwin_app_common)
target_compile_options(haptictwin-fit PRIVATE ${HAPTICTWIN_WARNINGS})
install(TARGETS haptictwin-fit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
