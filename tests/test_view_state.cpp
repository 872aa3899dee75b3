// What the views are fed: the lock-free triple buffer between a loop and the viewer thread, and
// the JSON frame of the browser view (docs/visual.md).
#include <gtest/gtest.h>

#include <thread>

#include "haptictwin/io/json.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/util/allocation_counter.hpp"
#include "haptictwin/visual/triple_buffer.hpp"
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

}  // namespace
}  // namespace haptictwin
