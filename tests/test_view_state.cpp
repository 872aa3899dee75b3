// What the views are fed: the lock-free triple buffer between a loop and the viewer thread, and
// the JSON frame of the browser view (docs/visual.md).
#include <gtest/gtest.h>

#include <limits>
#include <thread>

#include "haptictwin/io/json.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/util/allocation_counter.hpp"
#include "haptictwin/visual/triple_buffer.hpp"
#include "haptictwin/visual/twin_viewer.hpp"
#include "haptictwin/visual/view_state.hpp"

namespace haptictwin {
namespace {

TEST(TripleBuffer, ReaderGetsTheNewestCompleteValueAndNothingTwice) {
  struct Value {
    std::uint64_t k;
    double copies[32];
  };
  TripleBuffer<Value> buffer;
  Value out{};
  EXPECT_FALSE(buffer.read(out));
  constexpr std::uint64_t kN = 1'000'000;
  std::atomic<bool> done{false};
  bool consistent = true, increasing = true;
  std::uint64_t reads = 0, last = 0;
  std::thread reader([&] {
    Value v{};
    for (;;) {
      const bool finished = done.load();
      if (!buffer.read(v)) {
        if (finished) break;
        continue;
      }
      ++reads;
      for (double c : v.copies) consistent = consistent && c == static_cast<double>(v.k);
      increasing = increasing && v.k > last;
      last = v.k;
    }
  });
  const std::uint64_t before = getAllocationCount();
  for (std::uint64_t k = 1; k <= kN; ++k) {
    Value v;
    v.k = k;
    for (double& c : v.copies) c = static_cast<double>(k);
    buffer.write(v);
  }
  const std::uint64_t allocations = getAllocationCount() - before;
  done = true;
  reader.join();
  EXPECT_TRUE(consistent) << "a torn value was read";
  EXPECT_TRUE(increasing) << "a value was read twice or out of order";
  EXPECT_GT(reads, 0u);
  EXPECT_EQ(last, kN);  // the last write is always seen
  EXPECT_EQ(allocations, 0u);
}

TEST(ViewState, JsonCarriesTheBodyPosesOfTheModel) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("scara"));
  Twin twin(model, TwinParameters{}, TwinPlacement{});
  Vector6d w;
  w << 5, 0, 0, 0, 0, 0;
  for (int k = 0; k < 200; ++k) twin.step(1e-3, w);
  ViewState view;
  const std::uint64_t before = getAllocationCount();
  fillViewState(twin, "rendering", view);
  EXPECT_EQ(getAllocationCount() - before, 0u);
  EXPECT_STREQ(view.state, "rendering");
  const std::string json = toViewJson(*model, view);
  const std::vector<Eigen::Isometry3d> X_RC = model->calcBodyPoses(twin.getQ());
  const Json frame = Json::parse(json);
  // "bodies": the base (identity) then one pose per joint, p then quaternion.
  const Json& bodies = frame.at("bodies");
  ASSERT_EQ(bodies.size(), 1 + X_RC.size());
  EXPECT_EQ(bodies[0], Json({0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0}));
  for (std::size_t i = 0; i < X_RC.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(bodies[i + 1].at(static_cast<std::size_t>(k)).get<double>(),
                X_RC[i].translation()[k]);
    }
  }
  EXPECT_EQ(frame.at("state"), "rendering");
  EXPECT_EQ(frame.at("t").get<double>(), twin.getTime());
  EXPECT_EQ(frame.at("q").size(), static_cast<std::size_t>(model->getNumJoints()));
  EXPECT_EQ(frame.at("wrench_E_R").at(0).get<double>(), 5.0) << json;
  EXPECT_EQ(frame.at("X_RE").size(), 7u);
  EXPECT_EQ(json.find(' '), std::string::npos) << "a frame is compact: " << json;
}

// The browser parses every frame with JSON.parse: a non-finite number is written as null (JSON
// has no NaN; the web front-end shows null as no value), never as "nan".
TEST(ViewState, ANonFiniteValueIsNullAndTheFrameStillParses) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("scara"));
  const Twin twin(model, TwinParameters{}, TwinPlacement{});
  ViewState view;
  fillViewState(twin, "rendering", view);
  view.wrench_E_R[2] = std::numeric_limits<double>::quiet_NaN();
  view.qd[0] = std::numeric_limits<double>::infinity();
  const Json frame = Json::parse(toViewJson(*model, view));
  EXPECT_TRUE(frame.at("wrench_E_R").at(2).is_null());
  EXPECT_TRUE(frame.at("qd").at(0).is_null());
  EXPECT_TRUE(frame.at("wrench_E_R").at(0).is_number());
}

// The model description: a continuous joint's limits (infinite) are null (docs/visual.md).
TEST(ViewState, TheModelJsonHasNullLimitsForAContinuousJoint) {
  const RobotModel model = loadBuiltinModel("excavator");
  const Json j = Json::parse(makeViewModelJson(model, VisualModel{}));
  ASSERT_EQ(j.at("joints").size(), static_cast<std::size_t>(model.getNumJoints()));
  ASSERT_EQ(j.at("bodies").size(), static_cast<std::size_t>(model.getNumJoints()) + 1);
  EXPECT_EQ(j.at("bodies").at(0), "body_base");
  EXPECT_EQ(j.at("frame"), "R");
  int continuous = 0;
  for (int i = 0; i < model.getNumJoints(); ++i) {
    const Json& joint = j.at("joints").at(static_cast<std::size_t>(i));
    EXPECT_EQ(joint.at("name"), model.getJoint(i).name);
    if (model.getJoint(i).hasPositionLimits()) {
      EXPECT_EQ(joint.at("lower").get<double>(), model.getJoint(i).lower);
    } else {
      ++continuous;
      EXPECT_TRUE(joint.at("lower").is_null() && joint.at("upper").is_null()) << joint;
    }
  }
  EXPECT_EQ(continuous, 1) << "excavator_swing";
}

}  // namespace
}  // namespace haptictwin
