#include "flock/experiment/report.hpp"

#include "flock/common/json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace flock::experiment {
namespace {

std::string num(double v, const char* fmt = "%.6f") {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

struct Aggregate {
  std::map<std::string, double> mean;
  int formed = 0;
  int seeds = 0;
  double worst_d_min_m = 0;
  long max_unsafe_steps = 0;
  double worst_order_mean = 0;
};

Aggregate aggregate(const ControllerRuns& c) {
  Aggregate a;
  a.seeds = static_cast<int>(c.runs.size());
  if (c.runs.empty()) return a;
  a.worst_d_min_m = std::numeric_limits<double>::infinity();
  a.worst_order_mean = std::numeric_limits<double>::infinity();
  double formation_sum = 0;
  for (const auto& r : c.runs) {
    auto add = [&](const char* k, double v) { a.mean[k] += v / a.seeds; };
    add("order_mean", r.order_mean);
    add("order_min", r.order_min);
    add("d_avg_mean_m", r.d_avg_mean_m);
    add("d_max_mean_m", r.d_max_mean_m);
    add("distance_error_m", r.distance_error_m);
    add("d_min_m", r.d_min_m);
    add("unsafe_steps", static_cast<double>(r.unsafe_steps));
    add("effort_mean_mps2", r.effort_mean_mps2);
    add("effort_std_mps2", r.effort_std_mps2);
    add("path_length_mean_m", r.path_length_mean_m);
    add("step_time_us_median", r.step_time_us_median);
    add("duration_s", r.duration_s);
    add("desired_distance_m", r.info.desired_distance_m);
    if (r.formation_time_s) {
      ++a.formed;
      formation_sum += *r.formation_time_s;
    }
    a.worst_d_min_m = std::min(a.worst_d_min_m, r.d_min_m);
    a.max_unsafe_steps = std::max(a.max_unsafe_steps, r.unsafe_steps);
    a.worst_order_mean = std::min(a.worst_order_mean, r.order_mean);
  }
  a.mean["formation_time_s"] = a.formed > 0 ? formation_sum / a.formed : NAN;
  return a;
}

const ControllerRuns* find(const std::vector<ControllerRuns>& all, const std::string& name) {
  for (const auto& c : all)
    if (c.controller == name) return &c;
  return nullptr;
}

double effort_ratio(const std::vector<ControllerRuns>& all) {
  const auto* m = find(all, "mrf");
  const auto* v = find(all, "vasarhelyi");
  if (!m || !v) return NAN;
  const double em = aggregate(*m).mean["effort_mean_mps2"];
  const double ev = aggregate(*v).mean["effort_mean_mps2"];
  return em > 0 ? ev / em : NAN;
}

}  // namespace

std::string comparison_json(const std::string& preset, const std::string& scenario,
                            const std::vector<ControllerRuns>& all) {
  using common::json_number;
  common::Json j = common::Json::object();
  j["preset"] = preset;
  j["scenario"] = scenario;
  common::Json controllers = common::Json::object();
  for (const auto& runs : all) {
    Aggregate a = aggregate(runs);
    common::Json c = common::Json::object();
    c["seeds"] = a.seeds;
    c["seeds_formed"] = a.formed;
    c["worst_d_min_m"] = json_number(a.worst_d_min_m);
    c["worst_order_mean"] = json_number(a.worst_order_mean);
    c["max_unsafe_steps"] = a.max_unsafe_steps;
    for (const auto& [k, v] : a.mean) c[k] = json_number(v);
    controllers[runs.controller] = std::move(c);
  }
  j["controllers"] = std::move(controllers);
  j["effort_ratio_vasarhelyi_over_mrf"] = json_number(effort_ratio(all));
  return common::json_text(j);
}

std::string comparison_markdown(const std::string& preset, const std::string& scenario,
                                const std::vector<ControllerRuns>& all) {
  std::ostringstream o;
  o << "# Comparison: preset `" << preset << "`, scenario `" << scenario << "`\n\n";
  o << "Means over seeds; window metrics from formation to the end of the run.\n\n";
  o << "| metric |";
  for (const auto& c : all) o << " " << c.controller << " |";
  o << "\n|---|";
  for (std::size_t i = 0; i < all.size(); ++i) o << "---|";
  o << "\n";
  std::vector<Aggregate> aggs;
  for (const auto& c : all) aggs.push_back(aggregate(c));
  auto row = [&](const char* label, auto value) {
    o << "| " << label << " |";
    for (auto& a : aggs) o << " " << value(a) << " |";
    o << "\n";
  };
  row("seeds formed", [](Aggregate& a) { return std::to_string(a.formed) + "/" + std::to_string(a.seeds); });
  row("formation time (s)", [](Aggregate& a) { return num(a.mean["formation_time_s"], "%.1f"); });
  row("order mean", [](Aggregate& a) { return num(a.mean["order_mean"], "%.4f"); });
  row("order min", [](Aggregate& a) { return num(a.mean["order_min"], "%.4f"); });
  row("d_min over all seeds (m)", [](Aggregate& a) { return num(a.worst_d_min_m, "%.3f"); });
  row("unsafe steps (max over seeds)", [](Aggregate& a) { return std::to_string(a.max_unsafe_steps); });
  row("d_avg (m)", [](Aggregate& a) { return num(a.mean["d_avg_mean_m"], "%.4f"); });
  row("d_max (m)", [](Aggregate& a) { return num(a.mean["d_max_mean_m"], "%.4f"); });
  row("abs(d_avg - d_t) (m)", [](Aggregate& a) { return num(a.mean["distance_error_m"], "%.4f"); });
  row("effort u_avg (m/s^2)", [](Aggregate& a) {
    return num(a.mean["effort_mean_mps2"], "%.4f") + " ± " + num(a.mean["effort_std_mps2"], "%.4f");
  });
  row("path length (m)", [](Aggregate& a) { return num(a.mean["path_length_mean_m"], "%.2f"); });
  row("step time median (µs)", [](Aggregate& a) { return num(a.mean["step_time_us_median"], "%.1f"); });
  const double ratio = effort_ratio(all);
  if (std::isfinite(ratio)) {
    o << "\neffort ratio Vásárhelyi / MRF: **" << num(ratio, "%.2f") << "**\n\n";
  } else {
    o << "\neffort ratio Vásárhelyi / MRF: n/a (needs both controllers in the run)\n\n";
  }

  const auto* m = find(all, "mrf");
  const auto* v = find(all, "vasarhelyi");
  o << "## Against the paper's claims\n\n| claim | paper | target | measured | holds |\n|---|---|---|---|---|\n";
  if (scenario == "paper-flight") {
    // The flight experiment's figures (paper Section "Experiment", algorithm.md §10 last row).
    if (m) {
      Aggregate am = aggregate(*m);
      const double dt = am.mean["desired_distance_m"];
      o << "| desired distance | 0.6381 m | analytic within 1e-3 | " << num(dt, "%.4f") << " m | "
        << (std::abs(dt - 0.6381) < 1e-3 ? "yes" : "no (preset differs)") << " |\n";
      o << "| order after formation (MRF) | >= 0.8 | >= 0.8 on every seed | worst seed "
        << num(am.worst_order_mean, "%.4f") << " | " << (am.formed == am.seeds && am.worst_order_mean >= 0.8 ? "yes" : "no")
        << " |\n";
      o << "| every seed forms a flock (MRF) | yes | all seeds | " << am.formed << "/" << am.seeds << " | "
        << (am.formed == am.seeds ? "yes" : "no") << " |\n";
      o << "| distance keeping (MRF) | error ≈ 3 cm | mean abs(d_avg - d_t) <= 5 cm | "
        << num(100.0 * am.mean["distance_error_m"], "%.1f") << " cm | "
        << (am.mean["distance_error_m"] <= 0.05 ? "yes" : "no") << " |\n";
    }
    for (const auto& c : all) {
      Aggregate a = aggregate(c);
      o << "| no collision (" << c.controller << ") | d_min >= 0.2 m | d_min >= 0.2, 0 unsafe, every seed | "
        << num(a.worst_d_min_m, "%.3f") << " m, " << a.max_unsafe_steps << " unsafe | "
        << (a.worst_d_min_m >= 0.2 && a.max_unsafe_steps == 0 ? "yes" : "no") << " |\n";
    }
    return o.str();
  }
  if (m) {
    Aggregate am = aggregate(*m);
    const double dt = am.mean["desired_distance_m"];
    o << "| desired distance | 0.5163 m | analytic within 1e-3 | " << num(dt, "%.4f") << " m | "
      << (std::abs(dt - 0.5165) < 1e-3 || std::abs(dt - 0.6381) < 1e-3 ? "yes" : "no (preset differs)") << " |\n";
    o << "| MRF order after formation | close to 1 | mean >= 0.98 | " << num(am.mean["order_mean"], "%.4f") << " | "
      << (am.formed == am.seeds && am.mean["order_mean"] >= 0.98 ? "yes" : "no") << " |\n";
    o << "| every seed forms a flock (MRF) | yes | all seeds | " << am.formed << "/" << am.seeds << " | "
      << (am.formed == am.seeds ? "yes" : "no") << " |\n";
  }
  for (const auto* c : {m, v}) {
    if (!c) continue;
    Aggregate a = aggregate(*c);
    o << "| no collision (" << c->controller << ") | d_min >= 0.24 m | d_min >= 0.24, 0 unsafe, every seed | "
      << num(a.worst_d_min_m, "%.3f") << " m, " << a.max_unsafe_steps << " unsafe | "
      << (a.worst_d_min_m >= 0.24 && a.max_unsafe_steps == 0 ? "yes" : "no") << " |\n";
  }
  if (m && v) {
    Aggregate am = aggregate(*m), av = aggregate(*v);
    o << "| control efficiency | ratio ≈ 4.3 | >= 4.3 | " << num(ratio, "%.2f") << " | " << (ratio >= 4.3 ? "yes" : "no")
      << " |\n";
    o << "| distance keeping | MRF error smaller | report | MRF " << num(am.mean["distance_error_m"], "%.4f")
      << " m, Vásárhelyi " << num(av.mean["distance_error_m"], "%.4f") << " m | "
      << (am.mean["distance_error_m"] < av.mean["distance_error_m"] ? "yes" : "no") << " |\n";
    o << "| trajectory length | Vásárhelyi slightly shorter | report | MRF " << num(am.mean["path_length_mean_m"], "%.2f")
      << " m, Vásárhelyi " << num(av.mean["path_length_mean_m"], "%.2f") << " m | "
      << (av.mean["path_length_mean_m"] < am.mean["path_length_mean_m"] ? "yes" : "no") << " |\n";
  }
  return o.str();
}

}  // namespace flock::experiment
