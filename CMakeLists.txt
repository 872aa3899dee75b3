cmake_minimum_required(VERSION 3.20)
project(HapticTwin VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(HAPTICTWIN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HAPTICTWIN_BUILD_APPS "Build the apps" ON)
option(HAPTICTWIN_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
# Both off by default; tools/sanitize-and-fuzz.sh turns them on in its own build dir (clang only,
# docs/testing.md). SANITIZE: everything we compile with ASan + UBSan, UB fatal. FUZZ: also the
# libFuzzer targets in fuzz/ and coverage instrumentation for them (implies SANITIZE).
option(HAPTICTWIN_SANITIZE "Build with -fsanitize=address,undefined (clang)" OFF)
option(HAPTICTWIN_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies HAPTICTWIN_SANITIZE)"
       OFF)
# HAPTICTWIN_INVARIANT checks of internal invariants (include/haptictwin/util/invariant.hpp) are
# compiled in without NDEBUG; this option compiles them in any build type (for every target, so
# the tests see the library's setting). tools/sanitize-and-fuzz.sh turns it on.
option(HAPTICTWIN_CHECK_INVARIANTS "Compile in the internal invariant checks even with NDEBUG" OFF)
if(HAPTICTWIN_CHECK_INVARIANTS)
  add_compile_definitions(HAPTICTWIN_CHECK_INVARIANTS)
endif()
if(HAPTICTWIN_SANITIZE OR HAPTICTWIN_FUZZ)
  # Both languages: the ROS 2 messages' generated C (ros2/) is instrumented too.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HAPTICTWIN_SANITIZE/HAPTICTWIN_FUZZ need clang for C and C++ "
                        "(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++), not "
                        "${CMAKE_C_COMPILER_ID} and ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(_ht_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  add_compile_options(${_ht_sanitizers} -fno-omit-frame-pointer -O1 -g)
  add_link_options(${_ht_sanitizers})
  if(HAPTICTWIN_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# --- Simbody: our Release build only -------------------------------------------------------------
# Debian's libsimbody-dev is built without NDEBUG (debug text on every contact step, ~10x slower).
# tools/install-deps.sh builds Simbody 3.7 in Release into this prefix; we never fall back.
set(HAPTICTWIN_SIMBODY_PREFIX "/opt/haptictwin/simbody" CACHE PATH
    "Prefix of the Release Simbody build made by tools/install-deps.sh")
if(NOT EXISTS "${HAPTICTWIN_SIMBODY_PREFIX}/.haptictwin-release-build")
  message(FATAL_ERROR
    "No Release Simbody build in ${HAPTICTWIN_SIMBODY_PREFIX} (marker "
    ".haptictwin-release-build missing). Run tools/install-deps.sh first; Debian's "
    "libsimbody-dev is a debug-asserting build and is not accepted.")
endif()
find_package(Simbody 3.7 REQUIRED CONFIG PATHS "${HAPTICTWIN_SIMBODY_PREFIX}" NO_DEFAULT_PATH)
get_filename_component(_ht_simbody_prefix_real "${HAPTICTWIN_SIMBODY_PREFIX}" REALPATH)
foreach(_ht_dir IN ITEMS "${Simbody_INCLUDE_DIR}" "${Simbody_LIB_DIR}")
  get_filename_component(_ht_dir_real "${_ht_dir}" REALPATH)
  string(FIND "${_ht_dir_real}" "${_ht_simbody_prefix_real}" _ht_pos)
  if(NOT _ht_pos EQUAL 0)
    message(FATAL_ERROR "Simbody resolved to ${_ht_dir}, outside our Release build in "
                        "${HAPTICTWIN_SIMBODY_PREFIX}; refusing to use it.")
  endif()
endforeach()
message(STATUS "Simbody (Release build): ${Simbody_LIB_DIR}")
# How libhaptictwin links Simbody (docs/performance.md, "Build and link"). install-deps builds static libraries
# (PIC; the cycle's sources also as GCC LTO bytecode, patch 0004): linked into libhaptictwin with
# their symbols kept out of its interface, so the linker and optimiser may treat Simbody's code
# as ours. With HAPTICTWIN_SIMBODY_LTO, our two engine TUs are compiled with -flto and the library
# is linked with LTO: Simbody's code is inlined into our engine (about a minute of CPU per link of
# libhaptictwin; OFF, which links with -fno-lto, for a faster edit-build loop). The fat objects
# also carry plain code, so clang (tools/sanitize-and-fuzz.sh) and OFF link them as usual. A prefix
# with shared libraries only is linked as before.
set(HAPTICTWIN_SIMBODY_LTO_DEFAULT OFF)
if(Simbody_STATIC_LIBRARIES AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(HAPTICTWIN_SIMBODY_LTO_DEFAULT ON)
endif()
option(HAPTICTWIN_SIMBODY_LTO "Link-time optimisation across Simbody and our engine (GCC)"
       ${HAPTICTWIN_SIMBODY_LTO_DEFAULT})

# --- Other dependencies (Debian packages) --------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
pkg_check_modules(CONSOLE_BRIDGE REQUIRED IMPORTED_TARGET console_bridge)
pkg_check_modules(KDL REQUIRED IMPORTED_TARGET orocos-kdl)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
# Boost.Beast (header-only) serves the browser view; Program_options is for the apps.
find_package(Boost 1.74 REQUIRED)
# libcrypto: HMAC-SHA256 tags and random session ids of the node <-> device protocol.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# Every JSON we write and read (summaries, sidecars, the node's report, the browser view).
find_package(nlohmann_json 3.10 REQUIRED)
# Eclipse Cyclone DDS (Debian's cyclonedds-dev, idlc from cyclonedds-tools): the ROS 2 interface.
find_package(CycloneDDS 0.10 REQUIRED)
# yaml-cpp (Debian's libyaml-cpp-dev): joint_limits YAML and JointTrajectory YAML (src/program).
find_package(yaml-cpp 0.7 REQUIRED)

set(HAPTICTWIN_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

# --- Built-in models: the URDFs in models/ compiled into the library ----------------------------
file(GLOB HAPTICTWIN_MODEL_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/models/*.urdf)
set(HAPTICTWIN_BUILTIN_CPP ${CMAKE_BINARY_DIR}/generated/builtin_model_data.cpp)
include(cmake/EmbedModels.cmake)
haptictwin_embed_models("${HAPTICTWIN_BUILTIN_CPP}" ${HAPTICTWIN_MODEL_FILES})

# --- Library -------------------------------------------------------------------------------------
# Installed binaries find our own library and the Release Simbody without LD_LIBRARY_PATH.
# (A static Simbody is inside libhaptictwin: its lib dir has nothing to load.)
if(Simbody_STATIC_LIBRARIES)
  set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  set(HAPTICTWIN_SIMBODY_LINK ${Simbody_STATIC_LIBRARIES})
else()
  set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/../${CMAKE_INSTALL_LIBDIR};${Simbody_LIB_DIR}")
  set(HAPTICTWIN_SIMBODY_LINK ${Simbody_LIBRARIES})
endif()
add_library(haptictwin SHARED
  src/adapter.cpp
  src/twin.cpp
  src/twin_parameters.cpp
  src/felt_mass.cpp
  src/wrench_sign.cpp
  src/contact/collision_mesh.cpp
  src/contact/contact_parameters.cpp
  src/contact/scene.cpp
  src/contact/twin_collision.cpp
  src/contact/urdf_collision.cpp
  src/engine/contact_system.cpp
  src/engine/engine_options.cpp
  src/engine/lcp_solver.cpp
  src/engine/reference_engine.cpp
  src/engine/simbody_engine.cpp
  src/engine/step_bounds.cpp
  src/engine/step_guard.cpp
  src/engine/stop_stepper.cpp
  src/io/trajectory_recorder.cpp
  src/io/trajectory_csv.cpp
  src/io/session_summary.cpp
  src/io/timed_csv.cpp
  src/io/csv_cells.cpp
  src/io/wrench_log_replay.cpp
  src/util/sha256.cpp
  src/util/step_count.cpp
  src/io/atomic_file.cpp
  src/model/artificial_inertia.cpp
  src/model/builtin_models.cpp
  src/model/joint.cpp
  src/model/kdl_chain.cpp
  src/model/haptic_robot_model.cpp
  src/fit/haptic_robot_ik.cpp
  src/fit/workspace_fit.cpp
  src/fit/placement_search.cpp
  src/fit/fit_plot.cpp
  src/model/robot_model.cpp
  src/model/urdf_loader.cpp
  src/model/model_limits.cpp
  src/model/urdf_parse.cpp
  src/model/urdf_text.cpp
  src/model/urdf_xml.cpp
  src/sim/closed_loop.cpp
  src/sim/rotation_math.cpp
  src/sim/scripted_wrench.cpp
  src/sim/simulated_haptic_robot.cpp
  src/sim/simulated_operator.cpp
  src/io/gnuplot_plots.cpp
  src/io/gnuplot_run.cpp
  src/io/host_port.cpp
  src/io/json.cpp
  src/io/pose_columns.cpp
  src/io/closest_names.cpp
  src/io/input_file.cpp
  src/program/joint_limits.cpp
  src/program/joint_limits_yaml.cpp
  src/program/joint_program.cpp
  src/program/joint_samples.cpp
  src/program/joint_trajectory_yaml.cpp
  src/program/limit_check.cpp
  src/program/program_csv.cpp
  src/program/retiming.cpp
  src/program/velocity_plot.cpp
  src/program/waypoint_reduction.cpp
  src/node/cycle_stats.cpp
  src/node/haptic_node.cpp
  src/node/link_report.cpp
  src/node/link_session.cpp
  src/node/packet_auth.cpp
  src/node/periodic_clock.cpp
  src/node/protocol.cpp
  src/node/sensor_conditioner.cpp
  src/node/session_writer.cpp
  src/node/setpoint_limiter.cpp
  src/node/simulated_haptic_device.cpp
  src/node/simulated_station.cpp
  src/node/startup_ramp.cpp
  src/node/tracking_path.cpp
  src/node/udp_haptic_device.cpp
  src/node/udp_socket.cpp
  src/visual/desktop_view.cpp
  src/visual/gltf_export.cpp
  src/visual/mesh_file.cpp
  src/visual/twin_viewer.cpp
  src/visual/view_state.cpp
  src/visual/visual_model.cpp
  src/visual/web_view_server.cpp
  ${HAPTICTWIN_BUILTIN_CPP})
add_library(HapticTwin::haptictwin ALIAS haptictwin)
target_include_directories(haptictwin PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
target_link_libraries(haptictwin
  PUBLIC Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE ${HAPTICTWIN_SIMBODY_LINK} PkgConfig::URDFDOM PkgConfig::TINYXML PkgConfig::CONSOLE_BRIDGE
          PkgConfig::KDL PkgConfig::ASSIMP Boost::headers OpenSSL::Crypto yaml-cpp)
# Where meshes and the built browser view are found without options: the source tree first,
# then the install prefix.
set_property(SOURCE src/visual/visual_model.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  HAPTICTWIN_DEFAULT_MESH_PATH="${CMAKE_SOURCE_DIR}/models:${CMAKE_INSTALL_FULL_DATADIR}/haptictwin/models")
set_property(SOURCE src/visual/twin_viewer.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  HAPTICTWIN_DEFAULT_WEB_DIRS="${CMAKE_SOURCE_DIR}/web/dist:${CMAKE_INSTALL_FULL_DATADIR}/haptictwin/web")
target_include_directories(haptictwin SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
if(Simbody_STATIC_LIBRARIES)
  # Simbody's archives are the only static libraries in libhaptictwin: none of their symbols
  # is exported (calls stay direct, and LTO sees the whole of what it may optimise).
  target_link_options(haptictwin PRIVATE "LINKER:--exclude-libs,ALL")
  if(HAPTICTWIN_SIMBODY_LTO)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      message(FATAL_ERROR "HAPTICTWIN_SIMBODY_LTO needs GCC: install-deps' objects carry GCC's "
                          "LTO bytecode (configure with -DHAPTICTWIN_SIMBODY_LTO=OFF)")
    endif()
    set_property(SOURCE src/engine/simbody_engine.cpp src/engine/stop_stepper.cpp APPEND PROPERTY
      COMPILE_OPTIONS -flto=auto -fno-fat-lto-objects)
    target_link_options(haptictwin PRIVATE -flto=auto)
  elseif(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC runs its LTO step on any linked object carrying bytecode, fat or not, unless told.
    target_link_options(haptictwin PRIVATE -fno-lto)
  endif()
endif()
target_include_directories(haptictwin PRIVATE ${CMAKE_SOURCE_DIR}/src/model)
target_compile_options(haptictwin PRIVATE ${HAPTICTWIN_WARNINGS})
set_target_properties(haptictwin PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

# Counting operator new for apps and tests (never linked into the library itself).
add_library(haptictwin_alloc_counter STATIC src/util/allocation_counter.cpp)
target_include_directories(haptictwin_alloc_counter PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_options(haptictwin_alloc_counter PRIVATE ${HAPTICTWIN_WARNINGS})

# The ROS 2 messages' C types (ros2/): the ROS 2 device and its test peer.
add_subdirectory(ros2)

if(HAPTICTWIN_BUILD_APPS)
  find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
  add_subdirectory(apps)
endif()

if(HAPTICTWIN_BUILD_BENCHMARKS AND HAPTICTWIN_BUILD_APPS)
  add_subdirectory(bench)
endif()

if(HAPTICTWIN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(HAPTICTWIN_FUZZ)
  add_subdirectory(fuzz)
endif()

# --- Install and package config ------------------------------------------------------------------
install(TARGETS haptictwin EXPORT HapticTwinTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/haptictwin DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  PATTERN "util" EXCLUDE)
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/haptictwin/models)
install(DIRECTORY meshes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/haptictwin/meshes OPTIONAL)
install(DIRECTORY web/dist/ DESTINATION ${CMAKE_INSTALL_DATADIR}/haptictwin/web OPTIONAL)
install(EXPORT HapticTwinTargets NAMESPACE HapticTwin::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/HapticTwin)
configure_package_config_file(cmake/HapticTwinConfig.cmake.in
  ${CMAKE_BINARY_DIR}/HapticTwinConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/HapticTwin)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/HapticTwinConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/HapticTwinConfig.cmake
  ${CMAKE_BINARY_DIR}/HapticTwinConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/HapticTwin)
