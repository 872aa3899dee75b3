#!/usr/bin/env bash
# Installs everything HapticTwin needs on Debian 12 (bookworm), idempotently.
#
#  1. Debian packages: toolchain, Eigen, urdfdom, assimp, Boost.Program_options, GoogleTest,
#     Google Benchmark, KDL, gnuplot, MuJoCo (the benchmarks' yardstick), nlohmann-json,
#     Cyclone DDS with idlc, tshark.
#  2. The browser view's front-end (web/): npm ci and a vite build into web/dist, which the apps
#     serve with --serve (docs/visual.md).
#  3. Simbody 3.7 rebuilt in Release from Debian's own source package into $SIMBODY_PREFIX
#     (default /opt/haptictwin/simbody), with our patches (tools/simbody-patches/) applied.
#     Debian's libsimbody-dev is built without NDEBUG: its
#     SemiExplicitEulerTimeStepper prints debug text on every step with an engaged joint stop and
#     runs all its asserts (~10x slower). We never install libsimbody-dev.
#
# Skips each part when it is already in place, so a second run takes seconds.
# Must run as root (or with sudo available).
set -euo pipefail

SIMBODY_PREFIX=${SIMBODY_PREFIX:-/opt/haptictwin/simbody}
BUILD_ROOT=${HAPTICTWIN_BUILD_ROOT:-/var/tmp/haptictwin-deps}
JOBS=${JOBS:-$(nproc)}

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if ! command -v sudo >/dev/null 2>&1; then
    echo "install-deps: run as root, or install sudo: packages and /opt need root" >&2
    exit 1
  fi
  SUDO="sudo"
fi

log() { printf '[install-deps] %s\n' "$*"; }

PACKAGES=(
  build-essential cmake pkg-config git ca-certificates
  libeigen3-dev liburdfdom-dev liburdfdom-headers-dev libassimp-dev
  libboost-program-options-dev libgtest-dev libgmock-dev libbenchmark-dev
  liborocos-kdl-dev gnuplot-nox clang-format patch
  # The speed yardstick of bench/bench_engines (docs/performance.md).
  libmujoco-dev
  # Simbody's build dependencies (visualizer included: the visual-rendering work uses it).
  libblas-dev liblapack-dev freeglut3-dev libxi-dev libxmu-dev dpkg-dev
  # Views: Boost.Beast (headers), a virtual X display and screenshots for the desktop view's
  # test, Chromium for the browser view's headless test.
  libboost-dev xvfb x11-apps netpbm libgl1-mesa-dri chromium
  # libcrypto (OpenSSL): the protocol's HMAC-SHA256 tags and random session ids.
  libssl-dev
  # nlohmann-json: every JSON we write and read (summaries, sidecars, the node's report, views).
  nlohmann-json3-dev
  # Python 3: the test that runs the docs' example commands (tests/docs_examples_test.py).
  python3
  # PyYAML: tests/program_app_test.py parses the program's JointTrajectory YAML with it, as
  # `ros2 topic pub` does.
  python3-yaml
  # The ROS 2 interface (docs/ros2.md): Eclipse Cyclone DDS and its IDL compiler idlc; tshark
  # decodes the RTPS discovery traffic in the test of the names on the wire.
  cyclonedds-dev cyclonedds-tools tshark
  # yaml-cpp: ROS joint_limits YAML in and trajectory_msgs/JointTrajectory YAML out (haptictwin-program).
  libyaml-cpp-dev
  # Slurm and munge: tests/slurm_array_test.py runs examples/haptictwin-batch.sbatch on a real
  # one-node Slurm that it starts itself (docs/batch.md, "On a Slurm cluster").
  slurm-wlm munge
)

missing_packages() {
  local p
  for p in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      echo "$p"
    fi
  done
}

# --- 1. Debian packages -------------------------------------------------------------------------
mapfile -t MISSING < <(missing_packages)
if [ "${#MISSING[@]}" -gt 0 ]; then
  log "installing Debian packages: ${MISSING[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${MISSING[@]}"
else
  log "Debian packages: all present"
fi

# --- 2. The browser view's front-end ------------------------------------------------------------
REPO_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
WEB_DIR="$REPO_DIR/web"
if ! command -v npm >/dev/null 2>&1; then
  log "installing Node.js and npm (Debian's)"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nodejs npm
fi
web_built() {
  [ -f "$WEB_DIR/dist/index.html" ] && [ -d "$WEB_DIR/node_modules" ] &&
    [ -z "$(find "$WEB_DIR/index.html" "$WEB_DIR/src" "$WEB_DIR/package-lock.json" \
      "$WEB_DIR/vite.config.js" -newer "$WEB_DIR/dist/index.html" 2>/dev/null)" ]
}
if web_built; then
  log "browser view: built in $WEB_DIR/dist"
else
  log "building the browser view (npm ci, vite build) in $WEB_DIR"
  (cd "$WEB_DIR" && npm ci --no-audit --no-fund --loglevel=error && npm run --silent build) \
    >"$WEB_DIR/build.log" 2>&1 || {
    tail -n 40 "$WEB_DIR/build.log" >&2
    exit 1
  }
fi

# --- 3. Simbody 3.7 Release build ---------------------------------------------------------------
# Our patches to Simbody's source (tools/simbody-patches/, docs/performance.md): 0001 removes
# the heap allocations of the calls our stepper makes each cycle, 0002 builds Release at -O3.
# 0003 compiles the sources of a control cycle's work with GCC's -flto -ffat-lto-objects. Static
# libraries only, position-independent (they go into our shared libhaptictwin); gcc-ar and
# gcc-ranlib index the LTO objects. Our CMake links them with link-time optimisation across
# Simbody and our engine; clang (tools/sanitize-and-fuzz.sh) links their plain code
# (docs/performance.md).
PATCH_DIR="$REPO_DIR/tools/simbody-patches"
PATCHES_SHA=$(cat "$PATCH_DIR"/*.patch | sha256sum | cut -c1-16)
# Bump when the way we build Simbody changes, so existing prefixes are rebuilt.
# GCC's LTO bytecode is readable only by the GCC major version that wrote it: it is in the stamp.
SIMBODY_RECIPE="simbody-3.7 Release, static PIC, gcc-ar, gcc $(gcc -dumpversion), recipe 4, patches $PATCHES_SHA"

simbody_ok() {
  grep -qxF "$SIMBODY_RECIPE" "$SIMBODY_PREFIX/.haptictwin-release-build" 2>/dev/null &&
    [ -f "$SIMBODY_PREFIX/include/simbody/Simbody.h" ] &&
    [ -f "$SIMBODY_PREFIX/lib/libSimTKsimbody_static.a" ]
}

if simbody_ok; then
  log "Simbody Release build: present in $SIMBODY_PREFIX"
  exit 0
fi

# A deb-src entry of our own, derived from the machine's Debian apt source (never edited).
SRC_LIST=/etc/apt/sources.list.d/haptictwin-deb-src.sources
if ! apt-get indextargets 2>/dev/null | grep -q "Identifier: Sources"; then
  if [ -f /etc/apt/sources.list.d/debian.sources ]; then
    log "adding deb-src entry $SRC_LIST (derived from debian.sources)"
    sed -e 's/^Types:.*/Types: deb-src/' /etc/apt/sources.list.d/debian.sources |
      $SUDO tee "$SRC_LIST" >/dev/null
  elif [ -f /etc/apt/sources.list ]; then
    log "adding deb-src entry $SRC_LIST (derived from sources.list)"
    grep -E '^deb ' /etc/apt/sources.list | sed -e 's/^deb /deb-src /' |
      $SUDO tee "${SRC_LIST%.sources}.list" >/dev/null
  else
    echo "install-deps: no Debian apt source found to derive a deb-src entry from" >&2
    exit 1
  fi
  $SUDO apt-get update -qq
fi

mkdir -p "$BUILD_ROOT"
cd "$BUILD_ROOT"
# A fresh tree from Debian's source package every time we build, so that our patches always
# apply to pristine sources (an older version of them may be applied to a previous tree).
if ! ls simbody_3.7*.dsc >/dev/null 2>&1; then
  log "fetching Debian's simbody source package"
  apt-get source -qq --download-only simbody
fi
rm -rf "$BUILD_ROOT"/simbody-3.7*/
DSC=$(ls simbody_3.7*.dsc | head -n 1)
dpkg-source -x "$DSC" >"$BUILD_ROOT/extract.log" 2>&1 || {
  tail -n 20 "$BUILD_ROOT/extract.log" >&2
  exit 1
}
SRC_DIR=$(ls -d "$BUILD_ROOT"/simbody-3.7*/ | head -n 1)
SRC_DIR=${SRC_DIR%/}

for p in "$PATCH_DIR"/*.patch; do
  log "applying Simbody patch $(basename "$p")"
  patch -d "$SRC_DIR" -p1 -N -s <"$p" || {
    echo "install-deps: $(basename "$p") does not apply to $SRC_DIR" >&2
    exit 1
  }
done

log "configuring Simbody (Release) from $SRC_DIR"
rm -rf "$BUILD_ROOT/build"
mkdir -p "$BUILD_ROOT/build"
cmake -S "$SRC_DIR" -B "$BUILD_ROOT/build" \
  -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_INSTALL_PREFIX="$SIMBODY_PREFIX" \
  -DCMAKE_INSTALL_LIBDIR=lib \
  -DCMAKE_INSTALL_RPATH="$SIMBODY_PREFIX/lib" \
  -DSIMBODY_VISUALIZER_INSTALL_DIR="$SIMBODY_PREFIX/libexec/simbody" \
  -DBUILD_EXAMPLES=OFF -DBUILD_TESTING=OFF -DBUILD_TESTS_AND_EXAMPLES_STATIC=OFF \
  -DBUILD_TESTS_AND_EXAMPLES_SHARED=OFF -DBUILD_STATIC_LIBRARIES=ON \
  -DBUILD_DYNAMIC_LIBRARIES=OFF -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
  -DCMAKE_C_COMPILER=gcc -DCMAKE_CXX_COMPILER=g++ \
  -DCMAKE_AR="$(command -v gcc-ar)" -DCMAKE_RANLIB="$(command -v gcc-ranlib)" \
  -DBUILD_VISUALIZER=ON -DINSTALL_DOCS=OFF >"$BUILD_ROOT/configure.log" 2>&1 || {
  tail -n 40 "$BUILD_ROOT/configure.log" >&2
  exit 1
}

log "building Simbody with $JOBS jobs (about 6 minutes on 2 cores)"
cmake --build "$BUILD_ROOT/build" -j "$JOBS" >"$BUILD_ROOT/build.log" 2>&1 || {
  tail -n 40 "$BUILD_ROOT/build.log" >&2
  exit 1
}
# A prefix of ours from an older recipe may hold files this one does not install (recipe 3's
# shared libSimTK*.so would still be found by a loader or by a CMake that looks for them): remove
# Simbody's files there first. Only where our marker says we made the prefix.
if [ -f "$SIMBODY_PREFIX/.haptictwin-release-build" ]; then
  log "removing the previous Simbody build's files from $SIMBODY_PREFIX"
  $SUDO rm -rf "$SIMBODY_PREFIX"/lib/libSimTK* "$SIMBODY_PREFIX"/lib/cmake/simbody \
    "$SIMBODY_PREFIX"/lib/pkgconfig/simbody.pc "$SIMBODY_PREFIX"/include/simbody \
    "$SIMBODY_PREFIX"/libexec/simbody "$SIMBODY_PREFIX"/share/doc/simbody \
    "$SIMBODY_PREFIX/.haptictwin-release-build"
fi
$SUDO cmake --install "$BUILD_ROOT/build" >"$BUILD_ROOT/install.log" 2>&1 || {
  tail -n 40 "$BUILD_ROOT/install.log" >&2
  exit 1
}
echo "$SIMBODY_RECIPE" |
  $SUDO tee "$SIMBODY_PREFIX/.haptictwin-release-build" >/dev/null
log "Simbody Release build installed in $SIMBODY_PREFIX"
