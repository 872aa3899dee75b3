// The stop handler of haptictwin-node and haptictwin-device-sim: SIGINT and SIGTERM set the flag,
// through sigaction with SA_RESTART (stop_signals.hpp says why).
#include <gtest/gtest.h>

#include <csignal>

#include "stop_signals.hpp"

TEST(StopSignals, SigtermSetsTheFlagAndBothSignalsRestartInterruptedCalls) {
  const std::atomic<bool>& stop = haptictwin::app::installStopSignals();
  EXPECT_EQ(&stop, &haptictwin::app::installStopSignals());  // one flag
  for (const int signal : {SIGINT, SIGTERM}) {
    struct sigaction now {};
    ASSERT_EQ(sigaction(signal, nullptr, &now), 0);
    EXPECT_NE(now.sa_handler, SIG_DFL) << signal;
    EXPECT_NE(now.sa_flags & SA_RESTART, 0) << signal;
  }
  EXPECT_FALSE(stop.load());
  ASSERT_EQ(std::raise(SIGTERM), 0);  // the handler runs before raise returns
  EXPECT_TRUE(stop.load());
}
