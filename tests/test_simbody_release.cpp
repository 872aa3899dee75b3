// The Simbody this process runs on is our Release build (docs/simbody-engine.md). Debian's
// libsimbody-dev is built without NDEBUG, and two things tell the builds apart at run time:
// - each Simbody library says how it was compiled: SimTK_about_<lib>("debug") is "release" only
//   when NDEBUG was defined (SimTKcommon/src/About.cpp, Simbody/src/About.cpp);
// - SemiExplicitEulerTimeStepper prints its impact and dynamics phases to stdout under
//   #ifndef NDEBUG on every step with a proximal constraint. Our default stepper (StopStepper)
//   never runs that code, so the stdout check steps with Simbody's own stepper.
// A third check says where the libraries were loaded from: a copy under the configured prefix,
// which carries tools/install-deps.sh's marker, and not e.g. a system copy via LD_LIBRARY_PATH.
// With Simbody's static libraries (HAPTICTWIN_SIMBODY_STATIC), libhaptictwin holds Simbody's code
// with its symbols hidden: this test then links its own copy of the same archives (the same
// objects; their paths CMake checked to
// be under the prefix), asks their About functions, and checks that no Simbody shared library
// is loaded.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <link.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

namespace fs = std::filesystem;

// extern "C" in every Simbody library: void SimTK_about_<lib>(const char* key, int maxlen,
// char* value).
using AboutFunction = void (*)(const char*, int, char*);

/// Everything `run` writes to stdout (the file descriptor, so printf and std::cout alike).
template <class Run>
std::string captureStdout(const Run& run) {
  const std::string path = test::writeTempFile("stdout.txt", "");
  std::cout.flush();
  std::fflush(stdout);
  const int saved = ::dup(1);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (saved < 0 || f == nullptr) {
    ADD_FAILURE() << "cannot redirect stdout to " << path;
    return "";
  }
  ::dup2(::fileno(f), 1);
  run();
  std::cout.flush();
  std::fflush(stdout);
  ::dup2(saved, 1);
  ::close(saved);
  std::fclose(f);
  return test::readFile(path);
}

#ifdef HAPTICTWIN_SIMBODY_STATIC
extern "C" {
void SimTK_about_SimTKcommon(const char* key, int maxlen, char* value);
void SimTK_about_simmath(const char* key, int maxlen, char* value);
void SimTK_about_simbody(const char* key, int maxlen, char* value);
}

TEST(SimbodyRelease, TheLinkedSimbodyArchivesWereCompiledWithNdebug) {
  EXPECT_TRUE(fs::exists(fs::canonical(HAPTICTWIN_SIMBODY_PREFIX) / ".haptictwin-release-build"));
  for (const AboutFunction about :
       {&SimTK_about_SimTKcommon, &SimTK_about_simmath, &SimTK_about_simbody}) {
    char debug[32] = {};
    about("debug", sizeof(debug), debug);
    EXPECT_STREQ(debug, "release");
  }
  std::string loaded;
  ::dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* names) {
        const std::string name = info->dlpi_name;
        if (name.find("libSimTK") != std::string::npos) *static_cast<std::string*>(names) += name;
        return 0;
      },
      &loaded);
  EXPECT_EQ(loaded, "") << "a Simbody shared library is loaded beside the static one";
}
#else
constexpr const char* kAboutFunctions[] = {"SimTK_about_SimTKcommon", "SimTK_about_simmath",
                                           "SimTK_about_simbody"};

TEST(SimbodyRelease, EveryLoadedSimbodyLibraryWasCompiledWithNdebug) {
  // libhaptictwin links the three libraries, so they are loaded before main(). Ask them before
  // building any engine: code compiled with NDEBUG crashes against Debian's build (Simbody's
  // inline State code differs with NDEBUG), and a crash would hide the answer.
  const fs::path prefix = fs::canonical(HAPTICTWIN_SIMBODY_PREFIX);
  EXPECT_TRUE(fs::exists(prefix / ".haptictwin-release-build")) << prefix;
  for (const char* name : kAboutFunctions) {
    void* symbol = ::dlsym(RTLD_DEFAULT, name);
    ASSERT_NE(symbol, nullptr) << name << " is not loaded: is Simbody linked statically?";
    char debug[32] = {};
    reinterpret_cast<AboutFunction>(symbol)("debug", sizeof(debug), debug);
    EXPECT_STREQ(debug, "release") << name;
    Dl_info info{};
    ASSERT_NE(::dladdr(symbol, &info), 0) << name;
    const fs::path library = fs::canonical(info.dli_fname);
    const auto [end, unused] =
        std::mismatch(prefix.begin(), prefix.end(), library.begin(), library.end());
    EXPECT_TRUE(end == prefix.end()) << name << " comes from " << library << ", outside " << prefix;
  }
}

#endif

// A joint pushed into its limit for 200 steps with stdout redirected to a file, which must stay
// empty. Both steppers: kSemiExplicitEuler is the one Debian's build prints from.
TEST(SimbodyRelease, SteppingAnEngagedStopWritesNothingToStdout) {
  for (const auto stepper : {SimbodySolverOptions::Stepper::kSemiExplicitEuler,
                             SimbodySolverOptions::Stepper::kStopStepper}) {
    SCOPED_TRACE(stepper == SimbodySolverOptions::Stepper::kSemiExplicitEuler ? "kSemiExplicitEuler"
                                                                              : "kStopStepper");
    auto model = std::make_shared<const RobotModel>(loadBuiltinModel("scara"));
    SimbodySolverOptions solver;
    solver.stepper = stepper;
    auto engine = makeSimbodyEngine(model, TwinParameters{}, solver);
    Eigen::VectorXd q = model->getDefaultConfiguration();
    q[2] = model->getJoint(2).upper;  // the quill at its lower end stop
    engine->setState(0.0, q, Eigen::VectorXd::Zero(q.size()));
    Vector6d w = Vector6d::Zero();
    w[2] = -30.0;  // pushes the quill (axis 0 0 -1) further into its stop

    int engaged_steps = 0;
    const std::string printed = captureStdout([&] {
      for (int k = 0; k < 200; ++k) {
        engine->step(1e-3, w);
        if (engine->getLimitStates()[2] == LimitState::kAtUpper) ++engaged_steps;
      }
    });
    EXPECT_EQ(engaged_steps, 200);
    // Only the beginning: Debian's build prints about 2.7 kB per step.
    EXPECT_TRUE(printed.empty()) << "Simbody printed " << printed.size() << " bytes, beginning:\n"
                                 << printed.substr(0, 300);
  }
}

}  // namespace
}  // namespace haptictwin
