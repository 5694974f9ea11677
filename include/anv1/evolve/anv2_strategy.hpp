#pragma once
/// \file ANv2: ANv1's operators (Royal Family, checkered crossover with the Winner, adaptive mutation
/// resistance) in a strategy that keeps searching after it converges and judges its Winner on more
/// than one episode. Five mechanisms, each with a switch so that its share of the result can be
/// measured alone (docs/anv2.md):
///
/// 1. Re-evaluation (Such et al. 2017 re-evaluate their elite): the `elite` best individuals pass to
///    the next generation unchanged, so the task measures them again on fresh episodes; an elite's
///    fitness is the mean of all its measurements. The Winner is the individual with the highest
///    lower confidence bound mean - confidence * noise / sqrt(measurements), where `noise` is the
///    standard deviation the re-measured elites show (pooled). On a deterministic task the noise is 0
///    and a newcomer that scores higher wins at once; on a noisy one (Flappy's pipes) a single lucky
///    score does not displace an elite measured many times.
/// 2. Change and stagnation detection with triggered hypermutation (Cobb 1990): a change is a drop
///    of the elites' re-measured fitness below their means by more than `change_drop` of their level
///    and more than `change_noise` standard errors of the noise; stagnation is `stagnation_generations`
///    generations without a better Winner. Stagnation (and, with `hyper_on_change`, a change) makes the
///    crossovers' mutation jump (resistance `hyper_resistance`, magnitude x `hyper_magnitude`) for
///    `hyper_generations` generations; the Royal Family keeps ANv1's rate, so that the Winner's own line
///    is not lost while the rest searches. Measured (docs/anv2.md): after a change hypermutation did not help
///    re-learning (the immigrants do that), so it is off there by default; on a stagnant 2-DOF run it
///    is what leaves the trap. A change also forgets the elites' old measurements (they describe the
///    old world). A change that the generation itself already answers (its best score within
///    `change_drop` of the old level: an immigrant or a stored Winner that fits the new world) gets no
///    hypermutation and no extra immigrants. ANv1's resistance does the opposite on a change: it resets
///    to its start, the lowest mutation rate.
/// 3. Immigrants: every generation `random_immigrants` random genomes (Grefenstette 1992) and
///    `elite_immigrants` large-step mutants of the Winner (Yang 2007); after a change or stagnation
///    `immigrant_share` of the crossover slots as well, half of each kind.
/// 4. Behavioural diversity: the elites are chosen best first, skipping an individual that acts like
///    one already chosen on every probe input (behaviour.hpp), and half of the crossovers breed from
///    the other elites instead of the Winner, so the population carries more than one policy.
/// 5. Memory (Branke 1999): on a change the old world's Winner is stored (up to `memory_size`; one
///    that acts like a stored one replaces it, else the oldest goes), and every stored one that acts
///    unlike the elites is tried again in the next generation.
///
/// Next generation (N individuals), in slot order: the elites (slot 0 the Winner), the memory
/// entries tried after a change, the Royal Family (mutated Winner clones), the immigrants, then
/// checkered crossovers (the Winner's, or another elite's, with the others by this generation's
/// fitness, best first), each mutated. Slots are filled in that order until the population is full, so
/// a small population may have no crossovers. With elite 1 and every mechanism off, ANv2 is ANv1,
/// generation for generation (a test holds it to that).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/behaviour.hpp"

namespace anv1 {

/// ANv2's settings. `base` holds ANv1's (population, Royal Family, mutation, resistance schedule,
/// init, adaptive magnitude); defaults elsewhere were chosen on tuning seeds (docs/anv2.md).
struct Anv2Config {
  Anv1Config base{};

  bool reevaluation = true;    ///< mechanism 1; off: elites and Winner ranked on this generation's score
  int elite = 3;               ///< individuals kept unchanged and measured again (>= 1; at most population - 1)
  double confidence = 1.0;     ///< the Winner's lower confidence bound, in standard errors (>= 0)

  bool hypermutation = true;   ///< mechanism 2's response (detection runs whenever 2, 3 or 5 is on)
  bool hyper_on_change = false;  ///< hypermutate after a change too, not only after stagnation
  double change_drop = 0.3;    ///< relative drop of the elites' fitness that is a change, [0, 1]
  double change_noise = 3.0;   ///< ... and in standard errors of the measured noise, >= 0
  int stagnation_generations = 8;  ///< generations without a better Winner that count as stagnation; 0: never
  int hyper_generations = 3;   ///< generations the hypermutation lasts, >= 0
  double hyper_resistance = 0.5;  ///< mutation resistance while it lasts (the mutation probability is 1 - this)
  double hyper_magnitude = 2.0;   ///< factor on the mutation magnitude while it lasts, > 0

  bool immigrants = true;      ///< mechanism 3
  int random_immigrants = 6;   ///< random genomes (base.init) every generation
  int elite_immigrants = 1;    ///< large-step mutants of the Winner every generation
  double immigrant_share = 0.3;     ///< share of the crossover slots that become immigrants after a change, [0, 1]
  double immigrant_resistance = 0.5;  ///< an elite immigrant's mutation resistance, [0, 1]
  double immigrant_magnitude = 4.0;   ///< factor on the mutation magnitude for an elite immigrant, > 0

  bool diversity = true;       ///< mechanism 4
  /// Probe inputs (inputs x P) behaviours are compared on; empty: `random_probe_count` inputs ~ U(-1, 1).
  Eigen::MatrixXf probes;
  int random_probe_count = 32;

  bool memory = true;          ///< mechanism 5
  int memory_size = 5;         ///< stored Winners of past worlds (>= 1; at most the free slots are tried)

  /// Throws ConfigError naming the field (Anv2Config.<field>, Anv1Config.<field> for `base`).
  void validate() const {
    base.validate();
    // Counts of slots are "up to": a small population keeps what fits (elites first), so the defaults
    // hold for any population a command accepts.
    require_in("Anv2Config.elite", elite, 1, 1000000);
    require_at_least("Anv2Config.confidence", confidence, 0.0);
    require_in("Anv2Config.change_drop", change_drop, 0.0, 1.0);
    require_at_least("Anv2Config.change_noise", change_noise, 0.0);
    require_in("Anv2Config.stagnation_generations", stagnation_generations, 0, 1000000);
    require_in("Anv2Config.hyper_generations", hyper_generations, 0, 1000000);
    require_in("Anv2Config.hyper_resistance", hyper_resistance, 0.0, 1.0);
    require_in_left_open("Anv2Config.hyper_magnitude", hyper_magnitude, 0.0, kMaxMagnitude);
    require_in("Anv2Config.random_immigrants", random_immigrants, 0, 1000000);
    require_in("Anv2Config.elite_immigrants", elite_immigrants, 0, 1000000);
    require_in("Anv2Config.immigrant_share", immigrant_share, 0.0, 1.0);
    require_in("Anv2Config.immigrant_resistance", immigrant_resistance, 0.0, 1.0);
    require_in_left_open("Anv2Config.immigrant_magnitude", immigrant_magnitude, 0.0, kMaxMagnitude);
    require_in("Anv2Config.random_probe_count", random_probe_count, 1, 100000);
    require_in("Anv2Config.memory_size", memory_size, 1, 1000000);
  }
};

/// What made the strategy respond after a generation.
enum class Anv2Event : std::uint8_t { None = 0, Change = 1, Stagnation = 2 };

/// The measurements of one elite: count, mean and sum of squared deviations (Welford).
struct EliteRecord {
  std::uint64_t count = 0;
  double mean = 0.0;
  double m2 = 0.0;
  void add(double x) {
    ++count;
    const double d = x - mean;
    mean += d / static_cast<double>(count);
    m2 += d * (x - mean);
  }
};

/// The pooled standard deviation of the elites' repeated measurements; 0 until one has two.
inline double pooled_noise(const std::vector<EliteRecord>& elites) {
  double m2 = 0.0, dof = 0.0;
  for (const auto& e : elites)
    if (e.count >= 2) {
      m2 += e.m2;
      dof += static_cast<double>(e.count - 1);
    }
  return dof > 0 ? std::sqrt(m2 / dof) : 0.0;
}

/// Whether the elites' new measurements `now` (one per elite) against their records `before` are a
/// change: their mean drop exceeds `drop` of their mean level and `noise_sigmas` standard errors of
/// `noise`. The rule mechanism 2 runs, stated alone so that it can be tested alone.
inline bool is_change(const std::vector<EliteRecord>& before, const std::vector<double>& now, double drop,
                      double noise_sigmas, double noise) {
  if (before.empty() || before.size() != now.size()) return false;
  double delta = 0.0, level = 0.0;
  for (std::size_t i = 0; i < now.size(); ++i) {
    delta += now[i] - before[i].mean;
    level += std::abs(before[i].mean);
  }
  const double k = static_cast<double>(now.size());
  delta /= k;
  level /= k;
  return delta < 0.0 && -delta > drop * level && -delta > noise_sigmas * noise / std::sqrt(k);
}

/// The ANv2 strategy (see the file comment).
class Anv2Strategy : public Strategy {
 public:
  Anv2Strategy(Anv2Config cfg, MlpShape shape, std::uint64_t seed)
      : Strategy(std::move(shape), seed),
        cfg_(std::move(cfg)),
        resistance_(cfg_.base.resistance),
        magnitude_(cfg_.base.magnitude, cfg_.base.mutation_magnitude) {
    cfg_.validate();
    if (cfg_.probes.size() == 0)
      cfg_.probes = random_probes(shape_, cfg_.random_probe_count, -1.0, 1.0, derive_seed(seed, {0xbe4a}));
    require(cfg_.probes.rows() == shape_.inputs(), "Anv2Config.probes",
            "one row per net input (" + std::to_string(shape_.inputs()) + ")", std::to_string(cfg_.probes.rows()));
    population_ = random_population(shape_, cfg_.base.population, cfg_.base.init, rng_);
  }

  std::string name() const override { return "anv2"; }
  /// The resistance that bred the crossovers ask() now returns (the Royal Family's is ANv1's schedule's,
  /// the same but during hypermutation).
  double mutation_resistance() const override {
    return hyper_left_ > 0 ? std::min(resistance_.value(), cfg_.hyper_resistance) : resistance_.value();
  }
  const Anv2Config& config() const { return cfg_; }
  /// The mutation magnitude that bred the crossovers ask() now returns.
  double mutation_magnitude() const { return magnitude_.value() * (hyper_left_ > 0 ? cfg_.hyper_magnitude : 1.0); }
  /// The measurements of the elites in slots 0..elites().size() - 1 of ask()'s population.
  const std::vector<EliteRecord>& elites() const { return elites_; }
  /// The pooled noise of the elites' measurements (0 until one was measured twice).
  double noise() const { return pooled_noise(elites_); }
  /// What the last tell() detected.
  Anv2Event last_event() const { return last_event_; }
  /// Changes and stagnations detected so far.
  int changes() const { return changes_; }
  int stagnations() const { return stagnations_; }
  /// Generations of hypermutation left, counting the one ask() now returns.
  int hyper_left() const { return hyper_left_; }
  /// The stored Winners of past worlds, oldest first.
  const std::vector<Genome>& memory() const { return memory_; }

 protected:
  void breed(const std::vector<double>& fitness) override {
    const int n = cfg_.base.population;
    last_event_ = Anv2Event::None;

    // 1. The elites' new measurements; a change first, while their records describe the old world.
    std::vector<double> measured(elites_.size());
    for (std::size_t i = 0; i < elites_.size(); ++i) measured[i] = fitness[i];
    const bool detect = cfg_.hypermutation || cfg_.immigrants || cfg_.memory;
    const bool change =
        detect && is_change(elites_, measured, cfg_.change_drop, cfg_.change_noise, pooled_noise(elites_));
    bool answered = false;  // the generation already holds someone as good as the old world's Winner
    if (change) {
      double old = elites_.front().mean;
      for (const auto& e : elites_) old = std::max(old, e.mean);
      answered = *std::max_element(fitness.begin(), fitness.end()) >= old - cfg_.change_drop * std::abs(old);
    }
    if (change && cfg_.memory) remember(best_elite_genome());
    for (std::size_t i = 0; i < elites_.size(); ++i) {
      if (change) elites_[i] = EliteRecord{};
      elites_[i].add(measured[i]);
    }

    // 2. Every individual's estimate: an elite's record, a newcomer's one score.
    std::vector<EliteRecord> record(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      if (cfg_.reevaluation && static_cast<std::size_t>(i) < elites_.size()) record[static_cast<std::size_t>(i)] = elites_[static_cast<std::size_t>(i)];
      else record[static_cast<std::size_t>(i)].add(fitness[static_cast<std::size_t>(i)]);
    }
    const double noise = cfg_.reevaluation ? pooled_noise(elites_) : 0.0;
    std::vector<double> score(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < score.size(); ++i)
      score[i] = record[i].mean - cfg_.confidence * noise / std::sqrt(static_cast<double>(record[i].count));
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return score[static_cast<std::size_t>(a)] > score[static_cast<std::size_t>(b)];
    });
    const int w = order.front();
    const std::vector<int> chosen = choose_elites(order);

    // 3. Stagnation: no better Winner for stagnation_generations generations.
    const double winner_score = score[static_cast<std::size_t>(w)];
    if (change || !best_score_ || winner_score > *best_score_) {
      best_score_ = winner_score;
      stagnant_ = 0;
    } else {
      ++stagnant_;
    }
    const bool stagnation = detect && !change && cfg_.stagnation_generations > 0 &&
                            stagnant_ >= cfg_.stagnation_generations;
    if (stagnation) stagnant_ = 0;
    if (change) {
      ++changes_;
      last_event_ = Anv2Event::Change;
    } else if (stagnation) {
      ++stagnations_;
      last_event_ = Anv2Event::Stagnation;
    }
    const bool respond = (change && !answered) || stagnation;

    // 4. ANv1's schedules, on the Winner's mean; hypermutation over them.
    resistance_.update(record[static_cast<std::size_t>(w)].mean);
    if (generation_ > 0) {
      const auto beat = std::count_if(fitness.begin() + 1, fitness.end(), [&](double f) { return f > fitness[0]; });
      magnitude_.update(static_cast<double>(beat) / (n - 1));
    }
    if (hyper_left_ > 0) --hyper_left_;
    if (cfg_.hypermutation && (stagnation || (change && !answered && cfg_.hyper_on_change)))
      hyper_left_ = cfg_.hyper_generations;
    const double p_royal = resistance_.mutation_probability(), m_royal = magnitude_.value();
    const double p = 1.0 - mutation_resistance();  // the crossovers': hypermutation's when it lasts
    const double m = mutation_magnitude();

    // 5. The next generation, slot by slot.
    Population next(population_.rows(), n);
    int slot = 0;
    std::vector<EliteRecord> next_elites;
    for (int e : chosen) {
      next.col(slot++) = population_.col(e);
      next_elites.push_back(record[static_cast<std::size_t>(e)]);
    }
    // Without re-evaluation `record` holds this generation's score alone: an elite carries that one
    // measurement forward (what the change rule compares the next one with), no longer history.
    if (change && cfg_.memory) {
      std::vector<Behaviour> elite_behaviour;
      for (int e : chosen) elite_behaviour.push_back(behaviour_of(shape_, population_.col(e), cfg_.probes));
      for (const Genome& g : memory_) {
        if (slot >= n) break;
        if (!acts_like_any(behaviour_of(shape_, g, cfg_.probes), elite_behaviour)) next.col(slot++) = g;
      }
    }
    const Genome winner = population_.col(w);
    for (int r = 0; r < cfg_.base.royal_family && slot < n; ++r) {
      Genome child = winner;
      mutate(child, p_royal, m_royal, rng_, cfg_.base.mutation_kind);
      next.col(slot++) = child;
    }
    int random_count = 0, elite_count = 0;
    if (cfg_.immigrants) {
      random_count = cfg_.random_immigrants;
      elite_count = cfg_.elite_immigrants;
      if (respond) {
        const int extra = static_cast<int>(std::lround(cfg_.immigrant_share * std::max(0, n - slot - random_count - elite_count)));
        random_count += extra / 2;
        elite_count += extra - extra / 2;
      }
    }
    for (int i = 0; i < random_count && slot < n; ++i) next.col(slot++) = random_genome(shape_, cfg_.base.init, rng_);
    for (int i = 0; i < elite_count && slot < n; ++i) {
      Genome child = winner;
      mutate(child, 1.0 - cfg_.immigrant_resistance, magnitude_.value() * cfg_.immigrant_magnitude, rng_,
             cfg_.base.mutation_kind);
      next.col(slot++) = child;
    }
    // Partners by this generation's fitness, best first (ANv1's order), the Winner excluded.
    std::vector<int> partners;
    for (int i = 0; i < n; ++i)
      if (i != w) partners.push_back(i);
    std::stable_sort(partners.begin(), partners.end(), [&](int a, int b) {
      return fitness[static_cast<std::size_t>(a)] > fitness[static_cast<std::size_t>(b)];
    });
    for (int j = 0; slot < n; ++j) {
      // Even crossovers breed from the Winner; with diversity, odd ones from the other elites in turn.
      int parent = w;
      if (cfg_.diversity && j % 2 == 1 && chosen.size() > 1)
        parent = chosen[1 + static_cast<std::size_t>(j / 2) % (chosen.size() - 1)];
      int partner = partners[static_cast<std::size_t>(j) % partners.size()];
      if (partner == parent) partner = partners[static_cast<std::size_t>(j + 1) % partners.size()];
      auto kids = checkered_crossover(population_.col(parent), population_.col(partner));
      Genome child = (j % 2 == 0) ? std::move(kids.first) : std::move(kids.second);
      mutate(child, p, m, rng_, cfg_.base.mutation_kind);
      next.col(slot++) = child;
    }
    population_.swap(next);
    elites_ = std::move(next_elites);
  }

  // Anv2 state after the common part: ANv1's schedules (ScheduleState), u64 elite count and per elite u64 count, f64 mean, f64 m2; u32 hypermutation
  // generations left, u32 stagnant generations, u8 has-best, f64 best score, u32 changes, u32
  // stagnations, u8 last event; u64 memory count and a genome record per entry.
  void save_extra(BinaryWriter& w) const override {
    ScheduleState::write(w, resistance_, magnitude_);
    w.u64(elites_.size());
    for (const auto& e : elites_) {
      w.u64(e.count);
      w.f64(e.mean);
      w.f64(e.m2);
    }
    w.u32(static_cast<std::uint32_t>(hyper_left_));
    w.u32(static_cast<std::uint32_t>(stagnant_));
    w.u8(best_score_.has_value());
    w.f64(best_score_.value_or(0.0));
    w.u32(static_cast<std::uint32_t>(changes_));
    w.u32(static_cast<std::uint32_t>(stagnations_));
    w.u8(static_cast<std::uint8_t>(last_event_));
    w.u64(memory_.size());
    for (const auto& g : memory_) write_genome(w, g);
  }
  void load_extra(BinaryReader& r, std::uint32_t version) override {
    Loaded l;
    l.schedules = ScheduleState::read(r, version, cfg_.base);
    const std::uint64_t ne = r.u64();
    if (ne > static_cast<std::uint64_t>(cfg_.elite)) r.fail(std::to_string(ne) + " elites, this strategy keeps " + std::to_string(cfg_.elite));
    for (std::uint64_t i = 0; i < ne; ++i) {
      EliteRecord e;
      e.count = r.u64();
      e.mean = r.f64();
      e.m2 = r.f64();
      if (e.count == 0 || !std::isfinite(e.mean) || !(e.m2 >= 0.0) || !std::isfinite(e.m2))
        r.fail("elite " + std::to_string(i) + " has an impossible record");
      l.elites.push_back(e);
    }
    l.hyper_left = static_cast<int>(r.u32());
    l.stagnant = static_cast<int>(r.u32());
    const bool has_best = r.u8() != 0;
    const double best = r.f64();
    if (l.hyper_left < 0 || l.hyper_left > cfg_.hyper_generations)
      r.fail("hypermutation has " + std::to_string(l.hyper_left) + " generations left, more than " +
             std::to_string(cfg_.hyper_generations));
    if (l.stagnant < 0) r.fail("implausible stagnation count");
    if (has_best && !std::isfinite(best)) r.fail("best Winner score is not finite");
    l.best = has_best ? std::optional<double>(best) : std::nullopt;
    l.changes = static_cast<int>(r.u32());
    l.stagnations = static_cast<int>(r.u32());
    if (l.changes < 0 || l.stagnations < 0) r.fail("implausible event count");
    const std::uint8_t ev = r.u8();
    if (ev > 2) r.fail("unknown event code " + std::to_string(ev));
    l.event = static_cast<Anv2Event>(ev);
    const std::uint64_t nm = r.u64();
    if (nm > static_cast<std::uint64_t>(cfg_.memory_size))
      r.fail(std::to_string(nm) + " memory entries, this strategy keeps " + std::to_string(cfg_.memory_size));
    for (std::uint64_t i = 0; i < nm; ++i) l.memory.push_back(read_genome(r, shape_.num_params(), "memory entry"));
    loaded_ = std::move(l);
  }
  void commit_extra() override {
    loaded_.schedules.restore(resistance_, magnitude_);
    elites_ = std::move(loaded_.elites);
    hyper_left_ = loaded_.hyper_left;
    stagnant_ = loaded_.stagnant;
    best_score_ = loaded_.best;
    changes_ = loaded_.changes;
    stagnations_ = loaded_.stagnations;
    last_event_ = loaded_.event;
    memory_ = std::move(loaded_.memory);
  }

 private:
  // The elites, in `order` (best first): with diversity, one per behaviour until `elite` are found,
  // then the skipped ones best first if too few behaviours differ.
  std::vector<int> choose_elites(const std::vector<int>& order) const {
    const std::size_t want = static_cast<std::size_t>(std::min(cfg_.elite, cfg_.base.population - 1));
    std::vector<int> chosen;
    if (!cfg_.diversity) return std::vector<int>(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(want));
    std::vector<Behaviour> seen;
    std::vector<int> skipped;
    for (int i : order) {
      if (chosen.size() == want) break;
      Behaviour b = behaviour_of(shape_, population_.col(i), cfg_.probes);
      if (acts_like_any(b, seen)) {
        skipped.push_back(i);
        continue;
      }
      seen.push_back(std::move(b));
      chosen.push_back(i);
    }
    for (int i : skipped)
      if (chosen.size() < want) chosen.push_back(i);
    return chosen;
  }
  // The elite with the highest mean before this generation's measurement: the old world's Winner.
  Genome best_elite_genome() const {
    std::size_t best = 0;
    for (std::size_t i = 1; i < elites_.size(); ++i)
      if (elites_[i].mean > elites_[best].mean) best = i;
    return population_.col(static_cast<Eigen::Index>(best));
  }
  void remember(const Genome& g) {
    const Behaviour b = behaviour_of(shape_, g, cfg_.probes);
    for (auto& stored : memory_)
      if (behaviour_distance(behaviour_of(shape_, stored, cfg_.probes), b) == 0) {
        stored = g;
        return;
      }
    if (static_cast<int>(memory_.size()) == cfg_.memory_size) memory_.erase(memory_.begin());
    memory_.push_back(g);
  }

  struct Loaded {
    ScheduleState schedules;
    std::vector<EliteRecord> elites;
    int hyper_left = 0, stagnant = 0, changes = 0, stagnations = 0;
    std::optional<double> best;
    Anv2Event event = Anv2Event::None;
    std::vector<Genome> memory;
  };

  Anv2Config cfg_;
  MutationResistance resistance_;
  AdaptiveMagnitude magnitude_;
  std::vector<EliteRecord> elites_;  // slots 0..size-1 of population_ are these elites
  int hyper_left_ = 0;
  int stagnant_ = 0;
  std::optional<double> best_score_;
  int changes_ = 0, stagnations_ = 0;
  Anv2Event last_event_ = Anv2Event::None;
  std::vector<Genome> memory_;
  Loaded loaded_;  // read by load_extra, adopted by commit_extra
};

}  // namespace anv1
