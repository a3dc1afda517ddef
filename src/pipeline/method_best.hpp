#pragma once
// `--method best`: the whole recording adjusted at once (docs/method-best.md).
#include "pipeline/methods.hpp"

namespace trenchtrace::pipeline {

// Each walk's own errors, beyond the common heading offset, heading scale and step scale the
// adjustment estimates (docs/method-best.md, "Horizontal observations"). The defaults are the
// walk-to-walk errors measured on the simulator's scenarios (20-150 m walks); the stations' NEES
// test (tests/pipeline/nees_test.cpp) and bench/results/plan.md, accuracy.md were made with them.
struct WalkErrorModel {
  double distance_steps = 0.18;      // along: this many step lengths (where the walk starts and ends) ...
  double distance_fraction = 0.003;  // ... combined with this fraction of the walk (pace, step frequency)
  double azimuth_deg = 0.2;          // across: the walk's mean heading
};

// The barometric heights' own errors (estimate/height_adjustment.hpp), chosen like the walk's.
struct HeightErrorModel {
  double stop_m = 0.01;       // barometric height of a stop (noise, turbulence, holding)
  double walking_m = 0.02;    // the phone's height while walking, beyond the line between stops
  double held_m = 0.01;       // the phone held over the point during a stop
  // The weather's random walk beyond a linear drift (hPa/√s; the simulator's profile value: a
  // static barometer record's Allan deviation, `trenchtrace allan`, measures it for a phone).
  double barometer_random_walk_hPa_per_sqrt_s = 0.0005;
};

struct BestOptions {
  WalkErrorModel walk;
  HeightErrorModel height;
  // Of the phone GNSS errors (Gauss-Markov, whitened). Shorter than the simulated wander's 120 s:
  // the satellite-set jumps, the settling and the walking/static change of sigma decorrelate the
  // errors faster than one Gauss-Markov process; 40 s gave the smallest errors and honest bounds
  // in a sweep (docs/method-best.md, "GNSS correlation time").
  double gnss_correlation_time_s = 40.0;
  double gnss_sigma_floor_m = 1.5;        // reported accuracies are never trusted below this
};

MethodOutput runBestMethod(const PreparedSurvey& prepared, const BestOptions& options = {});

}  // namespace trenchtrace::pipeline
