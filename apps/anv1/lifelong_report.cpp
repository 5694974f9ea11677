#include "lifelong_report.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "anv1/core/files.hpp"
#include "anv1/tasks/center_task.hpp"
#include "statistics.hpp"

namespace anv1::cli {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;


json optional_list(const std::vector<std::optional<int>>& v) {
  json a = json::array();
  for (const auto& x : v) a.push_back(x ? json(*x) : json(nullptr));
  return a;
}

json converged_list(const std::vector<std::optional<int>>& v) {
  json a = json::array();
  for (const auto& x : v) a.push_back(x.has_value());
  return a;
}

int count_converged(const std::vector<std::optional<int>>& v) {
  return static_cast<int>(std::count_if(v.begin(), v.end(), [](const auto& x) { return x.has_value(); }));
}

double median_of(const std::vector<int>& v) {
  return quantile(std::vector<double>(v.begin(), v.end()), 0.5);
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (x >= 0) s += x, ++n;
  return n ? s / n : -1.0;
}

// mean_of for summary.json: null when nothing was measured.
json mean_or_null(const std::vector<double>& v) {
  const double m = mean_of(v);
  return m >= 0 ? json(m) : json(nullptr);
}

// Phase 1 has nothing to carry over; elsewhere the medians (unconverged runs counted at their cap) decide.
std::string finding(int phase, const PhaseOutcome& p, bool scratch) {
  if (phase == 0) return "the starting world (its scratch run is this run)";
  if (!scratch) return "not measured (--no-scratch)";
  const double c = median_of(p.carried_used), s = median_of(p.scratch_used);
  const int cc = count_converged(p.carried), sc = count_converged(p.scratch);
  if (c < s || (c == s && cc > sc)) return "carrying the population over helped";
  if (c > s || (c == s && cc < sc)) return "carrying the population over hurt";
  return "no difference";
}

std::string change_words(const LifelongPhase& p) {
  std::string w = p.change.mirror ? "camera mirrored" : "camera as mounted";
  if (p.change.reverse_yaw) w += ", yaw motor reversed";
  w += std::string(", goal ") + (p.goal == Reward::Center ? "centre" : "left third");
  w += p.object ? std::string(", ") + object_shape_name(p.object->shape) : ", objects drawn per episode";
  w += ", start";
  for (StartSide s : p.starts) w += std::string(" ") + start_side_name(s);
  return w;
}

std::string number_or_dash(double x) {
  if (x < 0) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

std::string optional_word(const std::optional<int>& x) { return x ? std::to_string(*x) : "-"; }

}  // namespace

void write_report(const fs::path& path, const LifelongOptions& o, const std::vector<LifelongPhase>& phases,
                  const std::vector<PhaseOutcome>& out, const std::vector<std::uint64_t>& seeds) {
  std::ostringstream r;
  r << "# anv1 lifelong\n\n"
    << "One population of " << o.pop << " lives through " << phases.size() << " worlds without restarting; each phase "
    << "runs until " << o.converge_count << " of " << o.pop << " score the maximum (every step of " << o.episodes
    << " from each of the phase's starts moves the object toward the goal or holds it there, judged "
       "by its effect in the image) or its generation cap. Perception: "
    << perception_name(o.perception) << ". Seeds " << seeds.front() << ".." << seeds.back() << ".\n\n"
    << "Generations: those a phase took to reach the stop rule, counting the first generation of the phase (1: "
       "the carried population already met it); medians count a run that did not converge at its cap.\n\n"
    << "| phase | world | measures | carried: converged | carried: median generations | scratch: converged | "
       "scratch: median generations | perception accuracy (carried) | finding |\n"
    << "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const PhaseOutcome& p = out[k];
    const int n = static_cast<int>(seeds.size());
    r << "| " << k + 1 << ". " << phases[k].name << " | " << change_words(phases[k]) << " | "
      << phase_measure_name(phases[k].measures) << " | " << count_converged(p.carried) << "/" << n << " | "
      << number_or_dash(median_of(p.carried_used)) << " | ";
    if (o.scratch) r << count_converged(p.scratch) << "/" << n << " | " << number_or_dash(median_of(p.scratch_used));
    else r << "- | -";
    r << " | " << number_or_dash(mean_of(p.carried_perception)) << " | " << finding(static_cast<int>(k), p, o.scratch)
      << " |\n";
  }
  r << "\nPer seed (carried / scratch generations, '-' = not within the cap):\n\n| phase |";
  for (std::uint64_t s : seeds) r << " seed " << s << " |";
  r << "\n|---|";
  for (std::size_t i = 0; i < seeds.size(); ++i) r << "---|";
  r << "\n";
  for (std::size_t k = 0; k < phases.size(); ++k) {
    r << "| " << phases[k].name << " |";
    for (std::size_t i = 0; i < seeds.size(); ++i)
      r << " " << optional_word(out[k].carried[i]) << " / " << (o.scratch ? optional_word(out[k].scratch[i]) : "-")
        << " |";
    r << "\n";
  }
  r << "\nlifelong_fitness.png: the first seed's carried run, best and normalized score per generation, the phase "
       "changes marked.\n";
  atomic_write_file(path, r.str());
}


void PhaseOutcome::add(bool scratch_run, int generations, bool converged, int cap, double perception) {
  (scratch_run ? scratch : carried).push_back(converged ? std::optional<int>(generations) : std::nullopt);
  (scratch_run ? scratch_used : carried_used).push_back(converged ? generations : cap);
  (scratch_run ? scratch_perception : carried_perception).push_back(perception);
}

json phase_entries(const std::vector<LifelongPhase>& phases, const std::vector<PhaseOutcome>& outcome, bool scratch,
                   long long steps_per_start) {
  json list = json::array();
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const PhaseOutcome& p = outcome[k];
    json e = schedule_json({phases[k]})["phases"][0];
    const double steps = static_cast<double>(steps_per_start) * static_cast<double>(phases[k].starts.size());
    e["perceive_act_steps_per_generation"] = steps;
    e["generations_to_recover"] = optional_list(p.carried);
    e["converged"] = converged_list(p.carried);
    e["converged_count"] = count_converged(p.carried);
    e["median_generations_to_recover"] = median_of(p.carried_used);
    e["median_steps_to_recover"] = median_of(p.carried_used) * steps;
    e["perception_accuracy"] = mean_or_null(p.carried_perception);
    if (scratch) {
      e["scratch_generations"] = optional_list(p.scratch);
      e["scratch_converged"] = converged_list(p.scratch);
      e["scratch_converged_count"] = count_converged(p.scratch);
      e["median_scratch_generations"] = median_of(p.scratch_used);
      e["median_scratch_steps"] = median_of(p.scratch_used) * steps;
      e["scratch_perception_accuracy"] = mean_or_null(p.scratch_perception);
    } else {
      e["scratch_generations"] = nullptr;
      e["scratch_converged"] = nullptr;
    }
    e["finding"] = finding(static_cast<int>(k), p, scratch);
    list.push_back(e);
  }
  return list;
}

void print_phases(const std::vector<LifelongPhase>& phases, const std::vector<PhaseOutcome>& outcome, std::size_t seeds,
                  bool scratch) {
  for (std::size_t k = 0; k < phases.size(); ++k)
    std::fprintf(stderr, "%d. %-22s carried %d/%zu, median %s generations; %s\n", static_cast<int>(k + 1),
                 phases[k].name.c_str(), count_converged(outcome[k].carried), seeds,
                 number_or_dash(median_of(outcome[k].carried_used)).c_str(),
                 finding(static_cast<int>(k), outcome[k], scratch).c_str());
}

}  // namespace anv1::cli
