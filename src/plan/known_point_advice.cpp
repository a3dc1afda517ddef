#include "plan/known_point_advice.hpp"

#include <algorithm>

namespace trenchtrace::plan {
namespace {

int stationsClassA(const Prediction& p) {
  int n = 0;
  for (const auto& s : p.stations) n += !s.known && s.class_xy == DtDictClass::A;
  return n;
}

int unknownStations(const Prediction& p) {
  return static_cast<int>(std::count_if(p.stations.begin(), p.stations.end(), [](const auto& s) { return !s.known; }));
}

// Better: more stations class A, then a smaller worst bound.
bool better(const Prediction& a, const Prediction& b) {
  const int na = stationsClassA(a), nb = stationsClassA(b);
  if (na != nb) return na > nb;
  return a.worstStationBound95Xy_m() < b.worstStationBound95Xy_m() - 1e-3;
}

}  // namespace

KnownPointAdvice adviseKnownPoints(const PlanRequest& plan, const std::function<void(int, int)>& progress) {
  KnownPointAdvice advice;
  PlannedRun run(plan.spec, plan.flexible_network);
  advice.as_planned = run.predict();
  advice.with_advice = advice.as_planned;
  std::vector<std::string> added_ids;
  int done = 0;
  for (int added = 0; added < plan.max_added_known_points && !advice.with_advice.allStationsClassA(); ++added) {
    const int candidates = unknownStations(advice.with_advice);
    if (candidates <= 1) break;  // the last unknown station made known leaves nothing to survey
    const int total = done + candidates;
    Prediction best_trial = advice.with_advice;
    std::string best_id;
    for (const auto& station : advice.with_advice.stations) {
      if (station.known) continue;
      std::vector<std::string> trial = added_ids;
      trial.push_back(station.id);
      const Prediction p = run.predict(trial);
      if (progress) progress(++done, total);
      if (better(p, best_trial)) best_trial = p, best_id = station.id;
    }
    if (best_id.empty()) break;  // no single station helps
    added_ids.push_back(best_id);
    advice.steps.push_back({best_id, stationsClassA(best_trial), best_trial.worstStationBound95Xy_m()});
    advice.with_advice = best_trial;
  }
  advice.class_a_everywhere = advice.with_advice.allStationsClassA();
  return advice;
}

}  // namespace trenchtrace::plan
