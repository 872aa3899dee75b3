#include "haptictwin/io/closest_names.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using haptictwin::closestNames;
using haptictwin::didYouMean;

namespace {
const std::vector<std::string> kOptions = {"duration",     "dt",     "d-joint", "d-cart-p",
                                           "d-cart-theta", "output", "profile", "push"};
}

TEST(ClosestNames, ATypoFindsTheOptionItMeant) {
  EXPECT_EQ(closestNames("duraton", kOptions), std::vector<std::string>{"duration"});
  EXPECT_EQ(closestNames("durtaion", kOptions), std::vector<std::string>{"duration"});  // a swap
  EXPECT_EQ(closestNames("OUTPUT", kOptions), std::vector<std::string>{"output"});      // case
  // a swap of neighbours is one edit: within a third of two bytes only as a swap
  EXPECT_EQ(closestNames("td", kOptions), std::vector<std::string>{"dt"});
}

TEST(ClosestNames, APrefixOrAPartFindsTheNamesThatHoldIt) {
  EXPECT_EQ(closestNames("dur", kOptions), std::vector<std::string>{"duration"});
  const std::vector<std::string> links = {"r_gripper_palm_link", "r_gripper_led_frame",
                                          "l_gripper_palm_link", "base_link"};
  // both contain it, the closer length first; not the left gripper (3 edits from 9 bytes)
  EXPECT_EQ(closestNames("r_gripper", links),
            (std::vector<std::string>{"r_gripper_led_frame", "r_gripper_palm_link"}));
  EXPECT_EQ(closestNames("base_link_extra", links), std::vector<std::string>{"base_link"});
}

TEST(ClosestNames, NothingImplausibleIsSuggested) {
  EXPECT_TRUE(closestNames("zzzzzz", kOptions).empty());
  EXPECT_TRUE(closestNames("", kOptions).empty());
  EXPECT_TRUE(closestNames("duration", kOptions).empty() ||
              closestNames("duration", kOptions).front() != "duration");  // never itself
  // one or two bytes match too much by containment: "d" is not in 'duration' as a suggestion
  EXPECT_EQ(closestNames("d", kOptions), std::vector<std::string>{"dt"});
}

TEST(ClosestNames, AtMostTheGivenCountBestFirst) {
  const std::vector<std::string> names = {"link1", "link2", "link3", "link4", "link10"};
  const std::vector<std::string> three = closestNames("link", names);
  EXPECT_EQ(three, (std::vector<std::string>{"link1", "link2", "link3"}));
  EXPECT_EQ(closestNames("link", names, 1).size(), 1u);
}

TEST(ClosestNames, HugeNamesCostBoundedWorkAndStillMatchByContainment) {
  const std::string huge(100'000, 'x');
  std::vector<std::string> many(10'000, std::string(200, 'y'));
  many.push_back("xxxx");
  EXPECT_EQ(closestNames(huge, many), std::vector<std::string>{"xxxx"});
}

TEST(ClosestNames, DidYouMeanQuotesAndJoinsThem) {
  EXPECT_EQ(didYouMean("duraton", kOptions, "--"), "did you mean '--duration'?");
  EXPECT_EQ(didYouMean("d-cart", kOptions, "--"), "did you mean '--d-cart-p' or '--d-cart-theta'?");
  EXPECT_EQ(didYouMean("zzzzzz", kOptions), "");
  EXPECT_EQ(didYouMean("link", {"link1", "link2", "link3"}),
            "did you mean 'link1', 'link2' or 'link3'?");
}
