// `anv1 flappy train`: one evolution run (ANv1 or the Batchu 2017 baseline) into a run folder.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

#include "anv1/tasks/flappy_task.hpp"
#include "cli.hpp"
#include "flappy.hpp"
#include "flappy_run.hpp"
#include "magnitude_column.hpp"
#include "mpi_run.hpp"
#include "run_folder.hpp"
#include "summary.hpp"

namespace anv1::cli {

namespace {

// config.json: every setting, the resolved network and the game's physics.
nlohmann::json config_json(const FlappyTrainOptions& o, const FlappyRun& run) {
  const FlappyConfig& game = run.game;
  nlohmann::json j = o;
  j["command"] = "flappy train";
  j["network"] = run.shape.describe();
  j["game"] = {{"screen", {game.screen_width, game.screen_height}},
               {"ground_y", game.ground_y},
               {"pipe_gap", game.pipe_gap},
               {"gap_top_range", {game.gap_top_min, game.gap_top_max}},
               {"scroll_speed", game.scroll_speed},
               {"flap_velocity", game.flap_velocity},
               {"gravity", game.gravity},
               {"max_fall_velocity", game.max_fall_velocity},
               {"fitness_per_frame", game.fitness_per_frame},
               {"fitness_per_pipe", game.fitness_per_pipe},
               {"first_pipe_read_early", game.first_pipe_read_early},
               {"pixels_per_meter", game.pixels_per_meter},
               {"time_step", game.time_step}};
  return j;
}

}  // namespace

nlohmann::json run_flappy_train(const FlappyTrainOptions& given) {
  const OpenedRun<FlappyTrainOptions> opened =
      open_run(flappy_train_table(), "flappy train", given, {kFlappyTrainKeysAddedLater, {}, {}});
  FlappyTrainOptions o = opened.options;
  const std::optional<RunFolder>& resumed = opened.resumed;
  if (!given.init_state.empty() && resumed)
    throw UsageError("--init-state starts a new run; --resume continues the run in '" + o.resume + "' as it began");
  if (o.hidden == 0) o.hidden = paper_hidden(o.algo);
  // Every value checked by the config it lands in, and the game and task built, before a file is written.
  const FlappyRun run = flappy_run(o, resolve_threads(o.threads));
  if (o.mpi && !mpi_lead(o.threads)) return nullptr;  // a worker rank: served rank 0, done
  std::unique_ptr<Strategy> strategy = run.make_strategy();
  FlappyTask task(run.game, strategy->shape());

  // A run from a saved state: the state is checked against this run's strategy before the folder is made.
  std::string init_state;
  if (!o.init_state.empty()) {
    try {
      init_state = read_strategy_state(o.init_state);
    } catch (const FileError& e) {
      throw UsageError("--init-state " + std::string(e.what()));  // the user's file: bad input
    }
    strategy->restore(init_state, "--init-state '" + o.init_state + "'");
    if (strategy->generation() >= o.generations)
      throw UsageError("--init-state '" + o.init_state + "' is at generation " +
                       std::to_string(strategy->generation()) + "; --generations " + std::to_string(o.generations) +
                       " leaves nothing to run");
  }
  nlohmann::json config = config_json(o, run);
  if (!o.init_state.empty()) {
    config["init_state"] = o.init_state;
    config["init_generation"] = strategy->generation();
  }
  const RunFolder folder = RunFolder::for_run(resumed, o.out, config);
  const std::filesystem::path kept_state = folder.dir / "init_state.bin";
  if (!init_state.empty()) atomic_write_file(kept_state, init_state);
  // A resumed run killed in its first generation starts over from where it began: its saved state.
  if (resumed && !folder.has_checkpoint() && std::filesystem::exists(kept_state))
    strategy->restore(read_strategy_state(kept_state),
                      "'" + kept_state.string() + "'");
  nlohmann::json spec = o;
  CommandTask evaluator(o.mpi, task, "flappy", spec);
  if (o.mpi) mpi_note_run_folder(folder.dir.string());
  std::unique_ptr<Task> column;
  Evolution ev(*strategy, with_magnitude_column(evaluator.task(), *strategy, column), run.evolution);
  RunReport report;
  report.mpi_summary = [&] { return evaluator.summary(); };
  report.title = "flappy " + name_of(o.algo) + " " + strategy->shape().describe() + " seed " + std::to_string(o.seed);
  report.fitness_label = "fitness (+1/frame, +25/pipe)";
  report.extend_summary = [&](nlohmann::json& s) {
    const GenerationRecord& last = ev.history().back();
    s["final_best_pipes"] = metric(last, "best_pipes");
    s["final_mean_pipes"] = metric(last, "mean_pipes");
    double best_pipes = 0;
    for (const auto& r : ev.history()) best_pipes = std::max(best_pipes, metric(r, "best_pipes"));
    s["best_pipes_any_generation"] = best_pipes;
    s["max_frames"] = o.max_frames;
    s["replay"] = "anv1 flappy play --genome " + shell_quoted((folder.dir / "champion.genome").string()) +
                  " --seed " + std::to_string(o.seed) + " --generation " + std::to_string(ev.champion_generation()) +
                  " --max-frames " + std::to_string(o.max_frames);
  };
  const nlohmann::json summary = run_in_folder(ev, folder, report, "flappy train");
  print_result(o.quiet, summary);
  return summary;
}

}  // namespace anv1::cli
