// `trenchtrace plan` against Monte-Carlo (issue 5): for every named scenario, the prediction
// (one run without random errors, plan/prediction.hpp) beside what `best` really reaches over
// many seeded runs of the same scenario with every error on (the accuracy benchmark's seeds).
//
//   bench_plan [--seeds N] [--threads N] [--scenarios a,b] [--out FILE] [--command TEXT]
//
// Run through bench/plan.sh (sets PROJ_DATA and the WMM file).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <random>

#include <unistd.h>

#include "monte_carlo.hpp"
#include "provenance.hpp"
#include "core/dtdict_class.hpp"
#include "core/errors.hpp"
#include "io/survey_file.hpp"
#include "pipeline/method_best.hpp"
#include "pipeline/prepared_survey.hpp"
#include "plan/prediction.hpp"
#include "sim/simulator.hpp"
#include "sim/truth_evaluation.hpp"

namespace fs = std::filesystem;
using namespace trenchtrace;

namespace {

struct MonteCarlo {
  int runs = 0, failed = 0;
  std::vector<double> horizontal, vertical;
  std::vector<std::vector<double>> horizontal_by_run, vertical_by_run;  // for the bootstrap
  std::size_t true_a_xy = 0, true_a_z = 0, claimed_a_xy = 0, claimed_a_z = 0;
};

sim::SimulationSpec scenarioSpec(const std::string& name, std::uint64_t seed) {
  sim::SimulationSpec spec = sim::namedScenario(name, seed);
  if (const char* wmm = std::getenv("TRENCHTRACE_WMM_COF")) spec.magnetic_model_path = wmm;
  return spec;
}

MonteCarlo runOne(const std::string& scenario, int seed, const fs::path& work) {
  MonteCarlo mc;
  const fs::path dir = work / (scenario + "-" + std::to_string(seed));
  try {
    const sim::SimulationOutput run = sim::simulateSurvey(scenarioSpec(scenario, bench::monteCarloSeed(scenario, seed)), dir.string());
    const Survey survey = io::readSurveyFile(run.survey_json);
    const auto truth = sim::readTruthCsv(run.truth_csv);
    const pipeline::PreparedSurvey prepared = pipeline::prepareSurvey(survey);
    const pipeline::MethodOutput best = pipeline::runBestMethod(prepared);
    for (std::size_t e = 0; e < prepared.epochs.size(); ++e) {
      const auto& p = best.epochs[e];
      const sim::TruthSample t = sim::truthAt(truth, prepared.epochs[e].time);
      const double dE = p.E_m - t.E_m, dN = p.N_m - t.N_m, dH = p.H_m - t.H_m;
      mc.horizontal.push_back(std::hypot(dE, dN));
      mc.vertical.push_back(std::abs(dH));
      mc.true_a_xy += std::max(std::abs(dE), std::abs(dN)) <= kClassABoundRigid_m;
      mc.true_a_z += std::abs(dH) <= kClassABoundRigid_m;
      mc.claimed_a_xy += classify(bound95Horizontal(p.P_m2[0][0], p.P_m2[1][1], p.P_m2[0][1]), false) == DtDictClass::A;
      mc.claimed_a_z += classify(bound95Vertical(p.P_m2[2][2]), false) == DtDictClass::A;
    }
    mc.runs = 1;
    mc.horizontal_by_run.push_back(mc.horizontal);
    mc.vertical_by_run.push_back(mc.vertical);
  } catch (const std::exception& e) {
    std::cerr << "\n" << scenario << " seed " << seed << ": " << e.what() << "\n";
    mc.failed = 1;
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  return mc;
}

void merge(MonteCarlo& into, const MonteCarlo& o) {
  into.runs += o.runs, into.failed += o.failed;
  into.horizontal.insert(into.horizontal.end(), o.horizontal.begin(), o.horizontal.end());
  into.horizontal_by_run.insert(into.horizontal_by_run.end(), o.horizontal_by_run.begin(), o.horizontal_by_run.end());
  into.vertical_by_run.insert(into.vertical_by_run.end(), o.vertical_by_run.begin(), o.vertical_by_run.end());
  into.vertical.insert(into.vertical.end(), o.vertical.begin(), o.vertical.end());
  into.true_a_xy += o.true_a_xy, into.true_a_z += o.true_a_z;
  into.claimed_a_xy += o.claimed_a_xy, into.claimed_a_z += o.claimed_a_z;
}

// 90 % interval of the pooled 95th percentile when the runs are drawn again (bootstrap over
// runs: within a run the epochs share the run's calibration and GNSS errors, so the runs, not the
// epochs, are the independent samples).
std::pair<double, double> bootstrapP95(const std::vector<std::vector<double>>& runs) {
  if (runs.empty()) return {0, 0};
  std::mt19937_64 rng(12345);
  std::uniform_int_distribution<std::size_t> pick(0, runs.size() - 1);
  std::vector<double> p95s, pooled;
  for (int b = 0; b < 400; ++b) {
    pooled.clear();
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const auto& r = runs[pick(rng)];
      pooled.insert(pooled.end(), r.begin(), r.end());
    }
    if (pooled.empty()) continue;
    const auto k = static_cast<std::ptrdiff_t>(std::ceil(0.95 * static_cast<double>(pooled.size())) - 1);
    std::nth_element(pooled.begin(), pooled.begin() + k, pooled.end());
    p95s.push_back(pooled[static_cast<std::size_t>(k)]);
  }
  std::sort(p95s.begin(), p95s.end());
  return {p95s[p95s.size() / 20], p95s[p95s.size() - 1 - p95s.size() / 20]};
}


std::string cell(double predicted, double simulated) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.2f | %.2f | %+.0f %%", predicted, simulated,
                simulated > 0 ? 100.0 * (predicted / simulated - 1.0) : 0.0);
  return buf;
}

std::string share(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * x);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  bench::MonteCarloOptions opt;
  try {
    opt = bench::parseMonteCarloOptions(argc, argv, "bench_plan", "bench/results/plan.md");
  } catch (const std::exception& e) {
    std::cerr << "bench_plan: " << e.what() << "\n";
    return 2;
  }
  const auto t_start = std::chrono::steady_clock::now();
  std::map<std::string, plan::Prediction> predicted;
  std::map<std::string, double> predict_seconds;
  for (const auto& s : opt.scenarios) {
    const auto t0 = std::chrono::steady_clock::now();
    predicted[s] = plan::predictSurvey(scenarioSpec(s, 1));
    predict_seconds[s] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  const fs::path work = fs::temp_directory_path() / ("trenchtrace-plan-bench-" + std::to_string(getpid()));
  std::map<std::string, MonteCarlo> simulated;
  bench::runEverySurvey(
      opt, [&](const std::string& scenario, int seed) { return runOne(scenario, seed, work); },
      [&](const std::string& scenario, const MonteCarlo& mc) { merge(simulated[scenario], mc); });
  std::error_code ec;
  fs::remove_all(work, ec);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  std::ostringstream md;
  md << "# `trenchtrace plan` against Monte-Carlo\n\n"
     << "For every scenario of the accuracy benchmark: what `plan` predicts from one run of the route\n"
     << "without random errors (the covariance `best` reports there, as a mixture of Gaussians over the\n"
     << "epochs; docs/plan.md), beside what `best` reaches over " << opt.seeds << " simulated runs with every error\n"
     << "on (the accuracy benchmark's seeds and profile). H = horizontal distance error, V = |dH| (m), at\n"
     << "every 1 Hz epoch; *dev.* = predicted / simulated - 1 (issue 5 asks for the 95th percentile within\n"
     << "±25 %). *true A* = share of epochs within 0.40 m on each axis; *claimed A* = share the survey\n"
     << "reports class A.\n\n"
     << "| scenario | runs | H p95 predicted | H p95 simulated | dev. | H p95 simulated, 90 % interval | V p95 predicted | V p95 simulated | dev. | H p50 predicted / simulated | true A XY predicted / simulated | claimed A XY predicted / simulated | true A Z predicted / simulated |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : opt.scenarios) {
    const plan::Prediction& p = predicted[s];
    const MonteCarlo& mc = simulated[s];
    const auto h = sim::errorStats(mc.horizontal), v = sim::errorStats(mc.vertical);
    const double n = std::max<double>(1.0, static_cast<double>(mc.horizontal.size()));
    char p50[64];
    std::snprintf(p50, sizeof p50, "%.2f / %.2f", p.p50_xy_m, h.p50_m);
    const auto [lo, hi] = bootstrapP95(mc.horizontal_by_run);
    char interval[64];
    std::snprintf(interval, sizeof interval, "%.2f - %.2f", lo, hi);
    md << "| " << s << " | " << mc.runs << " / " << mc.runs + mc.failed << " | " << cell(p.p95_xy_m, h.p95_m) << " | "
       << interval << " | " << cell(p.p95_z_m, v.p95_m) << " | " << p50 << " | " << share(p.share_true_a_xy) << " / "
       << share(static_cast<double>(mc.true_a_xy) / n) << " | " << share(p.share_claimed_a_xy) << " / "
       << share(static_cast<double>(mc.claimed_a_xy) / n) << " | " << share(p.share_true_a_z) << " / "
       << share(static_cast<double>(mc.true_a_z) / n) << " |\n";
  }
  md << "\nPrediction time per scenario (one simulation and one adjustment):";
  for (const auto& s : opt.scenarios) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " %s %.2f s;", s.c_str(), predict_seconds[s]);
    md << buf;
  }
  md << "\n\n- command: `" << opt.command << "`\n"
     << "- commit: " << bench_support::commitShort() << "\n"
     << "- machine: " << bench_support::machineSummary() << "\n";
  char buf[96];
  std::snprintf(buf, sizeof buf, "- run time: %.0f s on %d threads\n", seconds, opt.threads);
  md << buf;
  std::ofstream(opt.out) << md.str();
  std::cout << md.str();
  return 0;
}
