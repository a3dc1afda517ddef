#pragma once
// What a planned survey will reach, before anyone walks it (issue 5, `trenchtrace plan`).
//
// The planned route is simulated once without any random error (the phone's noise, the GNSS
// errors, the walker's variation switched off; the calibration's stated uncertainty kept) and
// processed by the `best` method. A least-squares adjustment's covariance depends on the
// geometry and on the stated uncertainties, not on the errors drawn: so this one run gives the
// covariance every real run of the plan would report, and from it the distribution of the errors
// to expect (plan/error_distribution.hpp). bench/plan checks the prediction against Monte-Carlo.
#include <memory>
#include <string>
#include <vector>

#include "core/dtdict_class.hpp"
#include "plan/error_distribution.hpp"
#include "sim/simulator.hpp"

namespace trenchtrace::plan {

struct StationPrediction {
  std::string id;
  bool known = false;
  double E_m = 0, N_m = 0, H_m = 0;          // the planned position
  double bound95_xy_m = 0, bound95_z_m = 0;  // what `best` would report (0 on a known point)
  DtDictClass class_xy = DtDictClass::C, class_z = DtDictClass::C;
};

struct EpochPrediction {
  double t_s = 0;           // since the start of the recording
  std::string phase;        // "static", "turn", "walk" (the plan's own timeline)
  double E_m = 0, N_m = 0;  // the planned position
  Covariance2 P_xy;
  double sigma_z_m = 0;
  double bound95_xy_m = 0, bound95_z_m = 0;
  DtDictClass class_xy = DtDictClass::C, class_z = DtDictClass::C;
};

struct Prediction {
  std::string name;
  double walked_m = 0, duration_s = 0;
  bool barometric = false;
  std::vector<StationPrediction> stations;  // in order of first visit
  std::vector<EpochPrediction> epochs;      // every 1 Hz epoch of the walk
  // The errors to expect over the epochs (a mixture of their Gaussians).
  double p50_xy_m = 0, p95_xy_m = 0, p50_z_m = 0, p95_z_m = 0;
  double share_true_a_xy = 0, share_true_a_z = 0;        // epochs truly within class A (expected)
  double share_claimed_a_xy = 0, share_claimed_a_z = 0;  // epochs the survey would report class A
  std::vector<std::string> warnings;                     // what `best` would say
  bool allStationsClassA() const;
  double worstStationBound95Xy_m() const;
};

// The factor on the receiver's reported sigma that, with the errors off (the report then is the
// model's sigma, here taken while walking), gives the adjustment the same mean GNSS information
// 1/max(report, floor)² as the scattered reports of a run with errors (GnssErrorSpec: a report
// pulled towards the epoch's own error by reported_error_weight, times exp(N(0, reported_scatter))).
// 1 for a receiver that reports its model's sigma; < 1 for scattered reports.
double informationEquivalentReportFactor(const sim::GnssErrorSpec& gnss, double floor_m);

// The spec with every random error switched off (what predictSurvey simulates).
sim::SimulationSpec withoutRandomErrors(sim::SimulationSpec spec);

// One run of a plan without random errors, simulated and prepared once, that `best` processes
// again with more stations known (the known-point advice's trials): only the survey's known
// flags change between predictions, so only the adjustment runs again. Throws as predictSurvey.
class PlannedRun {
 public:
  explicit PlannedRun(const sim::SimulationSpec& planned, bool flexible_network = false);
  ~PlannedRun();
  PlannedRun(const PlannedRun&) = delete;
  PlannedRun& operator=(const PlannedRun&) = delete;
  // The prediction with the plan's known stations and `also_known` (station ids) known.
  Prediction predict(const std::vector<std::string>& also_known = {});

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Simulates `planned` without random errors in a temporary folder (removed after), processes it
// with `best`. Throws ConfigError for a route the simulator cannot walk, ProcessingError when
// `best` cannot process it.
Prediction predictSurvey(const sim::SimulationSpec& planned, bool flexible_network = false);

}  // namespace trenchtrace::plan
