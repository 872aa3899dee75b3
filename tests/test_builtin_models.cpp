// The models in models/ are compiled in, load with their chains, and start at a home inside the
// limits.
#include <gtest/gtest.h>

#include "haptictwin/errors.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

TEST(BuiltinModels, EveryModelFileIsBuiltIn) {
  EXPECT_EQ(listBuiltinModels(), test::modelNames());
  EXPECT_EQ(getBuiltinModel("panda").urdf, test::readFile(test::modelPath("panda")));
}

TEST(BuiltinModels, LoadWithHomeInsideTheLimits) {
  const std::map<std::string, int> dof = {
      {"panda", 7}, {"scara", 4}, {"excavator", 4}, {"ur16e", 6}};
  for (const std::string& name : listBuiltinModels()) {
    SCOPED_TRACE(name);
    const BuiltinModel b = getBuiltinModel(name);
    EXPECT_FALSE(b.description.empty());
    const RobotModel m = loadBuiltinModel(name);
    ASSERT_TRUE(dof.count(name));
    EXPECT_EQ(m.getNumJoints(), dof.at(name));
    EXPECT_NO_THROW(m.checkConfiguration(getHomeConfiguration(b, m)));
  }
}

TEST(BuiltinModels, ScaleOverrideAndUnknownName) {
  const RobotModel m = loadBuiltinModel("excavator", 0.05);
  EXPECT_DOUBLE_EQ(m.getScale(), 0.05);
  try {
    getBuiltinModel("kuka");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("panda"), std::string::npos) << e.what();
  }
}

TEST(BuiltinModels, AMistypedNameGetsTheClosestBuiltIn) {
  try {
    getBuiltinModel("scarra");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "no built-in model 'scarra' (built-in: excavator, panda, scara, ur16e); did you "
                  "mean 'scara'?"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace haptictwin
