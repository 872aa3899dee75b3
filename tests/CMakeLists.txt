include(GoogleTest)

set(HAPTICTWIN_TESTS
  test_joint_limits_yaml
  test_joint_samples
  test_retiming
  test_adapter
  test_allocations
  test_builtin_models
  test_energy
  test_felt_mass
  test_engine_comparison
  test_impact_sweep
  test_invariants
  test_joint_limits
  test_kinematics
  test_lcp_solver
  test_haptic_node
  test_link_session
  test_node_timing
  test_packet_auth
  test_protocol
  test_udp_haptic_device
  test_view_state
  test_view_contact
  test_wrench_sign
  test_web_view_server
  test_visual_model
  test_sensor_conditioner
  test_session_writer
  test_setpoint_safety
  test_one_joint
  test_robot_model
  test_simbody_release
  test_simulation
  test_step_guard
  test_stop_stepper
  test_trajectory_io
  test_twin
  test_contact_engine
  test_urdf_corpus
  test_urdf_errors
  test_urdf_loader
  test_wrench_log_replay
  test_number_text
  test_closest_names
  test_collision_mesh
  test_scene
  test_twin_collision
  test_program_outputs
  test_workspace_fit)

# Helpers shared by the tests (and the solver-sweep tool).
add_library(haptictwin_test_support STATIC test_support.cpp impact_sweep.cpp)
target_link_libraries(haptictwin_test_support PUBLIC haptictwin PRIVATE PkgConfig::TINYXML)
target_include_directories(haptictwin_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(haptictwin_test_support PRIVATE
  HAPTICTWIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(haptictwin_test_support PRIVATE ${HAPTICTWIN_WARNINGS})

foreach(name IN LISTS HAPTICTWIN_TESTS)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE haptictwin_test_support haptictwin_alloc_counter
    GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${HAPTICTWIN_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# The JointTrajectory YAML is read back with yaml-cpp.
target_link_libraries(test_program_outputs PRIVATE yaml-cpp)

# The tag tests compare with libcrypto's EVP_MAC and count libcrypto's own allocations.
target_link_libraries(test_packet_auth PRIVATE OpenSSL::Crypto)
target_link_libraries(test_link_session PRIVATE OpenSSL::Crypto)
target_link_libraries(test_udp_haptic_device PRIVATE OpenSSL::Crypto)

# The ROS 2 device (ros2/, docs/ros2.md). Each test process takes a DDS domain of its own
# (dds_test_domain.hpp) on the loopback configuration; the ROS side in test_ros2_device is a
# second participant written with the plain C API and the generated types.
foreach(name IN ITEMS test_ros2_config test_ros2_device)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE haptictwin_ros2 haptictwin_ros2_msgs
    haptictwin_test_support haptictwin_alloc_counter GTest::gtest_main PkgConfig::URDFDOM)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src/ros2)
  target_compile_options(${name} PRIVATE ${HAPTICTWIN_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 LABELS ros2
    ENVIRONMENT "CYCLONEDDS_URI=file://${CMAKE_SOURCE_DIR}/tests/cyclonedds-loopback.xml")
endforeach()

# Checks at run time that the loaded Simbody libraries are the NDEBUG build under this prefix.
target_compile_definitions(test_simbody_release PRIVATE
  HAPTICTWIN_SIMBODY_PREFIX="${HAPTICTWIN_SIMBODY_PREFIX}")
target_link_libraries(test_simbody_release PRIVATE ${CMAKE_DL_LIBS})
if(Simbody_STATIC_LIBRARIES)
  target_compile_definitions(test_simbody_release PRIVATE HAPTICTWIN_SIMBODY_STATIC)
  target_link_libraries(test_simbody_release PRIVATE ${Simbody_STATIC_LIBRARIES})
  # It only asks the archives' About functions: no LTO step over their bytecode (GCC would run
  # one on every fat object it links, unasked).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_link_options(test_simbody_release PRIVATE -fno-lto)
  endif()
endif()

# Re-measures the impulse-solver table of docs/simbody-engine.md (not a test: it only reports).
add_executable(haptictwin-solver-sweep ${CMAKE_SOURCE_DIR}/tools/solver_sweep.cpp)
target_link_libraries(haptictwin-solver-sweep PRIVATE haptictwin_test_support)
target_compile_options(haptictwin-solver-sweep PRIVATE ${HAPTICTWIN_WARNINGS})

# The closed loop with the apps' scenarios, and the batch jobs (need the apps' shared code).
if(HAPTICTWIN_BUILD_APPS)
  foreach(name IN ITEMS test_closed_loop test_batch test_batch_outputs test_timed_csv
      test_batch_manifest test_option_ranges test_waypoints test_program_sessions
      test_stop_signals test_session_loop test_app_json test_option_tables test_command_line
      test_ros2_options test_batch_output_every test_batch_sweep test_contact_scene_meshes
      test_contact_scenario)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE haptictwin_test_support haptictwin_app_common
      GTest::gtest_main)
    target_compile_options(${name} PRIVATE ${HAPTICTWIN_WARNINGS})
    target_compile_definitions(${name} PRIVATE HAPTICTWIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    if(NOT name STREQUAL "test_contact_scenario")
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
    endif()
  endforeach()
  # The table session (about 10 s of CPU) is the fixture of all of test_contact_scenario's tests:
  # one process runs it once for all of them, where one ctest test per gtest test ran it 7 times.
  add_test(NAME TableSession COMMAND test_contact_scenario)
  set_tests_properties(TableSession PROPERTIES TIMEOUT 600)
  # The session loop's allocation count is checked with the process's allocation counter.
  target_link_libraries(test_session_loop PRIVATE haptictwin_alloc_counter)
  # The option-table test checks haptictwin-device-sim's options too.
  foreach(name IN ITEMS test_option_tables test_command_line)
    target_sources(${name} PRIVATE
      ${CMAKE_SOURCE_DIR}/apps/haptictwin-device-sim/device_sim_options.cpp)
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/apps/haptictwin-device-sim)
  endforeach()
endif()

# haptictwin-batch's reports, merges and --skip-done, through the binary as a user runs it.
if(HAPTICTWIN_BUILD_APPS)
  foreach(name IN ITEMS test_batch_report test_batch_merge test_batch_skip_done)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE haptictwin_test_support haptictwin_app_common
      GTest::gtest_main)
    target_compile_options(${name} PRIVATE ${HAPTICTWIN_WARNINGS})
    target_compile_definitions(${name} PRIVATE HAPTICTWIN_BATCH="$<TARGET_FILE:haptictwin-batch>")
    add_dependencies(${name} haptictwin-batch)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endforeach()
endif()

# cmake --install into a scratch prefix, then build and run a separate project against it with
# find_package(HapticTwin).
set(HT_INSTALL_TEST_DIR ${CMAKE_BINARY_DIR}/install-test)
add_test(NAME InstallAndFindPackage
  COMMAND ${CMAKE_COMMAND} -E env bash -c
    "set -e; rm -rf '${HT_INSTALL_TEST_DIR}'; \
     '${CMAKE_COMMAND}' --install '${CMAKE_BINARY_DIR}' --prefix '${HT_INSTALL_TEST_DIR}/prefix' >/dev/null; \
     '${CMAKE_COMMAND}' -S '${CMAKE_CURRENT_SOURCE_DIR}/install_consumer' -B '${HT_INSTALL_TEST_DIR}/build' \
       -DCMAKE_PREFIX_PATH='${HT_INSTALL_TEST_DIR}/prefix' >/dev/null; \
     '${CMAKE_COMMAND}' --build '${HT_INSTALL_TEST_DIR}/build' >/dev/null; \
     '${HT_INSTALL_TEST_DIR}/build/consumer'")
set_tests_properties(InstallAndFindPackage PROPERTIES
  PASS_REGULAR_EXPRESSION "consumer ok 4 joints" TIMEOUT 300)

# The committed meshes are what tools/make_meshes.py generates.
find_program(HT_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(HT_PYTHON3)
  add_test(NAME MeshesAreUpToDate
    COMMAND ${HT_PYTHON3} ${CMAKE_SOURCE_DIR}/tools/make_meshes.py --check
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  # and the example work cell's (issue 20)
  add_test(NAME CellMeshesAreUpToDate
    COMMAND ${HT_PYTHON3} ${CMAKE_SOURCE_DIR}/tools/make_cell_meshes.py --check
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()

# The node against the reference device process over loopback UDP. Timing-sensitive: run alone.
if(HAPTICTWIN_BUILD_APPS)
  add_executable(test_node_loopback test_node_loopback.cpp)
  target_link_libraries(test_node_loopback PRIVATE haptictwin GTest::gtest_main)
  target_compile_options(test_node_loopback PRIVATE ${HAPTICTWIN_WARNINGS})
  target_compile_definitions(test_node_loopback PRIVATE
    HAPTICTWIN_NODE="$<TARGET_FILE:haptictwin-node>"
    HAPTICTWIN_DEVICE_SIM="$<TARGET_FILE:haptictwin-device-sim>"
    HAPTICTWIN_BATCH="$<TARGET_FILE:haptictwin-batch>")
  add_dependencies(test_node_loopback haptictwin-node haptictwin-device-sim haptictwin-batch)
  gtest_discover_tests(test_node_loopback DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# The desktop view (Simbody's visualizer) under Xvfb, with a screenshot kept as an artifact.
if(HAPTICTWIN_BUILD_APPS)
  add_executable(screenshot_check screenshot_check.cpp)
  add_test(NAME DesktopViewScreenshot
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/desktop_view_test.sh $<TARGET_FILE:haptictwin-run>
            $<TARGET_FILE:screenshot_check> ${CMAKE_BINARY_DIR}/test-artifacts/desktop-view.png)
  set_tests_properties(DesktopViewScreenshot PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
endif()

# haptictwin-run's output checks and duration bounds (issue 13).
if(HAPTICTWIN_BUILD_APPS)
  add_test(NAME RunOutputs
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_outputs_test.sh $<TARGET_FILE:haptictwin-run>
            ${CMAKE_SOURCE_DIR}/models/scara.urdf)
  set_tests_properties(RunOutputs PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION "run outputs ok")
  # Real time and 2,000 loopback connections: serial, like the loopback tests.
  add_test(NAME RunWebLimits
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_web_limits_test.sh $<TARGET_FILE:haptictwin-run>
            ${CMAKE_SOURCE_DIR}/models/scara.urdf)
  set_tests_properties(RunWebLimits PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE
    PASS_REGULAR_EXPRESSION "web limits ok" SKIP_REGULAR_EXPRESSION "web limits skipped")
  add_test(NAME DeviceSimOptions
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/device_sim_options_test.sh
            $<TARGET_FILE:haptictwin-device-sim>)
  set_tests_properties(DeviceSimOptions PROPERTIES TIMEOUT 60
    PASS_REGULAR_EXPRESSION "device sim options ok")
endif()

# haptictwin-program from the command line: sessions of haptictwin-run, batch and a node-style
# CSV through it, every bad input of issue 17 refused with nothing published (docs/program.md).
if(HAPTICTWIN_BUILD_APPS AND HT_PYTHON3)
  add_test(NAME ProgramApp
    COMMAND ${HT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/program_app_test.py app
            --program $<TARGET_FILE:haptictwin-program> --run $<TARGET_FILE:haptictwin-run>
            --batch $<TARGET_FILE:haptictwin-batch> --models ${CMAKE_SOURCE_DIR}/models)
  set_tests_properties(ProgramApp PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "program app ok")
  # --ros2-publish to joint_trajectory_controller's side (ros2_trajectory_peer), in a DDS domain
  # of its own (dds_test_domain.sh).
  add_test(NAME ProgramRos2
    COMMAND bash -c ". '${CMAKE_CURRENT_SOURCE_DIR}/dds_test_domain.sh' && exec \"$@\"" _
            ${HT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/program_app_test.py ros2
            --program $<TARGET_FILE:haptictwin-program> --run $<TARGET_FILE:haptictwin-run>
            --models ${CMAKE_SOURCE_DIR}/models --peer $<TARGET_FILE:ros2_trajectory_peer>)
  set_tests_properties(ProgramRos2 PROPERTIES TIMEOUT 120 LABELS ros2
    PASS_REGULAR_EXPRESSION "program ros2 ok")
endif()

# The glTF round trip re-imports with assimp.
target_link_libraries(test_visual_model PRIVATE PkgConfig::ASSIMP)
target_link_libraries(test_view_contact PRIVATE PkgConfig::ASSIMP)

# The views with a scene and a body in contact (issue 20): the page's tint in headless Chromium,
# the desktop view's colours under Xvfb, both on view_contact_demo (poses and contact bits set,
# no engine).
if(HAPTICTWIN_BUILD_APPS)
  add_executable(view_contact_demo view_contact_demo.cpp)
  target_link_libraries(view_contact_demo PRIVATE haptictwin_test_support)
  target_compile_options(view_contact_demo PRIVATE ${HAPTICTWIN_WARNINGS})
  add_test(NAME BrowserViewContact
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_contact_test.sh browser
            $<TARGET_FILE:view_contact_demo> ${CMAKE_SOURCE_DIR}/web
            ${CMAKE_BINARY_DIR}/test-artifacts/browser-view-contact.png)
  add_test(NAME DesktopViewContact
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_contact_test.sh desktop
            $<TARGET_FILE:view_contact_demo> $<TARGET_FILE:screenshot_check>
            ${CMAKE_BINARY_DIR}/test-artifacts/desktop-view-contact.png)
  set_tests_properties(BrowserViewContact DesktopViewContact PROPERTIES TIMEOUT 180
    RUN_SERIAL TRUE)
endif()

# The browser view in headless Chromium (playwright-core from web/node_modules).
if(HAPTICTWIN_BUILD_APPS)
  add_test(NAME BrowserView
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_view_test.sh $<TARGET_FILE:haptictwin-run>
            ${CMAKE_SOURCE_DIR}/web ${CMAKE_BINARY_DIR}/test-artifacts/browser-view.png)
  set_tests_properties(BrowserView PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
endif()

# The benchmarks' MuJoCo yardstick, where libmujoco-dev is installed (bench/CMakeLists.txt).
if(TARGET haptictwin_mujoco_twin)
  add_executable(test_mujoco_twin test_mujoco_twin.cpp)
  target_link_libraries(test_mujoco_twin PRIVATE haptictwin_mujoco_twin haptictwin_alloc_counter
    GTest::gtest_main)
  target_compile_options(test_mujoco_twin PRIVATE ${HAPTICTWIN_WARNINGS})
  gtest_discover_tests(test_mujoco_twin DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()

# haptictwin-batch on a pseudo-terminal: colliding outputs exit 2, names shown escaped.
if(HAPTICTWIN_BUILD_APPS)
  add_test(NAME BatchTerminal
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/batch_tty_test.sh $<TARGET_FILE:haptictwin-batch>)
  set_tests_properties(BatchTerminal PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION "batch tty ok")
endif()

# README's and docs' example commands as written, in a temporary directory laid out like a
# checkout (issue 22; the rules for commands that cannot run unattended are in the script).
# The docs use ports 8080 and 47000: alone.
# DocsExamples' bound on a hang (s): 2.3x what it takes. Measured alone on 2 cores: 242-264 s in
# this Release build, 531 s in the ASan + UBSan build (2.2x slower), which therefore passes
# 1200 (tools/sanitize-and-fuzz.sh); at 600 there it once ran out beside another build.
set(HAPTICTWIN_DOCS_EXAMPLES_TIMEOUT 600 CACHE STRING "DocsExamples' timeout (s)")
if(HAPTICTWIN_BUILD_APPS AND HT_PYTHON3)
  # In a DDS domain of its own on the loopback (dds_test_domain.sh; the lock's descriptor
  # survives the exec), so the ROS 2 examples of docs/ros2.md meet only each other.
  add_test(NAME DocsExamples
    COMMAND bash -c ". '${CMAKE_CURRENT_SOURCE_DIR}/dds_test_domain.sh' && exec '${HT_PYTHON3}' \
            '${CMAKE_CURRENT_SOURCE_DIR}/docs_examples_test.py' '${CMAKE_SOURCE_DIR}' \
            '${CMAKE_BINARY_DIR}'")
  set_tests_properties(DocsExamples PROPERTIES TIMEOUT ${HAPTICTWIN_DOCS_EXAMPLES_TIMEOUT}
    RUN_SERIAL TRUE LABELS docs
    PASS_REGULAR_EXPRESSION "docs examples ok")
endif()

# examples/haptictwin-batch.sbatch on a real one-node Slurm started by the test (munged,
# slurmctld, slurmd in a temporary directory; needs root). About 1 min here: 16 jobs of about
# 1 s of CPU run about 3 times over (reference, array, cancelled array and its --skip-done).
# The TIMEOUT is above the sum of the test's own bounds (BOUND_S, 1570 s, printed first), so
# the test names the step that overran.
if(HAPTICTWIN_BUILD_APPS AND HT_PYTHON3)
  add_test(NAME SlurmArray
    COMMAND ${HT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.py ${CMAKE_SOURCE_DIR}
            ${CMAKE_BINARY_DIR})
  set_tests_properties(SlurmArray PROPERTIES TIMEOUT 1800 RUN_SERIAL TRUE LABELS slurm
    SKIP_RETURN_CODE 77 PASS_REGULAR_EXPRESSION "slurm array ok")
  if(CMAKE_VERSION VERSION_GREATER_EQUAL 3.27)  # SIGTERM first: the test cancels and stops
    set_tests_properties(SlurmArray PROPERTIES TIMEOUT_SIGNAL_NAME SIGTERM
      TIMEOUT_SIGNAL_GRACE_PERIOD 60)
  endif()
endif()

# The ROS 2 side for the tests of --device ros2 (tests/ros2_peer, docs/ros2.md): plain Cyclone
# DDS with the generated types, the simulated station; not installed.
# Its checks, IK and latency statistics are a library of their own, tested alone.
add_library(haptictwin_ros2_peer_checks STATIC
  ros2_peer/damped_ik.cpp ros2_peer/twin_checks.cpp ros2_peer/latency_stats.cpp)
target_link_libraries(haptictwin_ros2_peer_checks PUBLIC haptictwin haptictwin_ros2_msgs)
target_include_directories(haptictwin_ros2_peer_checks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ros2_peer)
target_compile_options(haptictwin_ros2_peer_checks PRIVATE ${HAPTICTWIN_WARNINGS})
add_executable(ros2_peer_checks_test ros2_peer_checks_test.cpp)
target_link_libraries(ros2_peer_checks_test PRIVATE haptictwin_ros2_peer_checks GTest::gtest_main)
target_compile_options(ros2_peer_checks_test PRIVATE ${HAPTICTWIN_WARNINGS})
gtest_discover_tests(ros2_peer_checks_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 60 LABELS ros2)
# joint_trajectory_controller's side for publishJointTrajectory (ros2_peer/trajectory_peer.cpp):
# plain Cyclone DDS, nothing of the publisher's code; not installed.
add_executable(ros2_trajectory_peer ros2_peer/trajectory_peer.cpp ros2_peer/peer_wire.cpp)
target_link_libraries(ros2_trajectory_peer PRIVATE haptictwin_ros2_msgs
  nlohmann_json::nlohmann_json)
target_compile_options(ros2_trajectory_peer PRIVATE ${HAPTICTWIN_WARNINGS})
# publishJointTrajectory against it: a DDS domain of its own (acquireTestDomain, passed to the
# peer as ROS_DOMAIN_ID) on the loopback configuration.
add_executable(test_joint_trajectory_publisher test_joint_trajectory_publisher.cpp)
target_link_libraries(test_joint_trajectory_publisher PRIVATE haptictwin_ros2 haptictwin_ros2_msgs
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_options(test_joint_trajectory_publisher PRIVATE ${HAPTICTWIN_WARNINGS})
target_compile_definitions(test_joint_trajectory_publisher PRIVATE
  HAPTICTWIN_TRAJECTORY_PEER="$<TARGET_FILE:ros2_trajectory_peer>")
add_dependencies(test_joint_trajectory_publisher ros2_trajectory_peer)
gtest_discover_tests(test_joint_trajectory_publisher DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 60 LABELS ros2
  ENVIRONMENT "CYCLONEDDS_URI=file://${CMAKE_SOURCE_DIR}/tests/cyclonedds-loopback.xml")
if(HAPTICTWIN_BUILD_APPS)
  add_executable(haptictwin-ros2-peer
    ros2_peer/main.cpp ros2_peer/peer_options.cpp ros2_peer/peer_dds.cpp ros2_peer/peer_wire.cpp)
  target_link_libraries(haptictwin-ros2-peer PRIVATE haptictwin_app_common
    haptictwin_ros2_peer_checks)
  target_compile_options(haptictwin-ros2-peer PRIVATE ${HAPTICTWIN_WARNINGS})
endif()

# haptictwin-node --device ros2 against the peer (tests/ros2_end_to_end_test.py), each in a DDS
# domain of its own (dds_test_domain.sh), so they may run at once; the 10 s closed loop and the
# SIGTERM run alone, as they need real time (a freeze would change the replay).
if(HAPTICTWIN_BUILD_APPS AND HT_PYTHON3)
  foreach(scenario IN ITEMS closed-loop reliable best-effort-pose silent-sensor wrong-frame sigterm
      driver-lost unreachable wire-names)
    add_test(NAME Ros2.${scenario}
      COMMAND bash -c ". '${CMAKE_CURRENT_SOURCE_DIR}/dds_test_domain.sh' && exec \"$@\"" _
              ${HT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/ros2_end_to_end_test.py ${scenario}
              --node $<TARGET_FILE:haptictwin-node> --peer $<TARGET_FILE:haptictwin-ros2-peer>
              --batch $<TARGET_FILE:haptictwin-batch>)
    set_tests_properties(Ros2.${scenario} PROPERTIES TIMEOUT 180 LABELS ros2
      PASS_REGULAR_EXPRESSION "ros2 ${scenario} ok" SKIP_RETURN_CODE 77)
  endforeach()
  set_tests_properties(Ros2.closed-loop Ros2.sigterm PROPERTIES RUN_SERIAL TRUE)
endif()

# haptictwin-fit and the node's reach check (docs/fit.md), in process.
if(HAPTICTWIN_BUILD_APPS)
  add_executable(test_fit_app test_fit_app.cpp)
  target_link_libraries(test_fit_app PRIVATE haptictwin_test_support haptictwin_app_common
    GTest::gtest_main)
  target_compile_options(test_fit_app PRIVATE ${HAPTICTWIN_WARNINGS})
  gtest_discover_tests(test_fit_app DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

# Contact everywhere a twin runs (issue 20): haptictwin-run and haptictwin-batch as a user runs
# them.
if(HAPTICTWIN_BUILD_APPS)
  add_executable(test_contact_apps test_contact_apps.cpp)
  target_link_libraries(test_contact_apps PRIVATE haptictwin_test_support haptictwin_app_common
    GTest::gtest_main)
  target_compile_options(test_contact_apps PRIVATE ${HAPTICTWIN_WARNINGS})
  target_compile_definitions(test_contact_apps PRIVATE
    HAPTICTWIN_RUN="$<TARGET_FILE:haptictwin-run>"
    HAPTICTWIN_BATCH="$<TARGET_FILE:haptictwin-batch>")
  add_dependencies(test_contact_apps haptictwin-run haptictwin-batch)
  gtest_discover_tests(test_contact_apps DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
