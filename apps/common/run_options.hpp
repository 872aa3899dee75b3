// haptictwin-run's options: the session (duration, dt, the scripted operator wrench, outputs),
// the model and twin (twinOptionTable) and the views, as --help and config files show them.
#pragma once

#include <boost/program_options.hpp>
#include <string>

#include "app_options.hpp"
#include "option_tables.hpp"
#include "view_options.hpp"

namespace haptictwin::app {

struct RunOptions {
  double duration_s = 10.0;  ///< simulated (s)
  double dt_s = 1e-3;        ///< control period (s)
  std::string profile = "tour";
  double force_amplitude_N = 25.0;
  double moment_amplitude_Nm = 2.0;
  std::string push = "0,0,0,0,0,0";                    ///< fx,fy,fz (N), mx,my,mz (N m)
  ReleaseTime release = ReleaseTime::atFraction(0.8);  ///< the operator lets go
  std::string output = "haptictwin-run.csv";
  std::string summary;
  unsigned record_every = 1;
  bool plot = true;
  std::string wrench_log;
  TwinOptions twin;
  ViewOptions view;
};

/// Every option of haptictwin-run, writing into `r` (which must outlive the parse).
boost::program_options::options_description describeRun(RunOptions& r);

}  // namespace haptictwin::app
