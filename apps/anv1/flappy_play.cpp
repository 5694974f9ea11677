// `anv1 flappy play`: one genome on the pipes of one generation of a run, optionally rendered.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "anv1/core/validate.hpp"
#include "anv1/env/flappy_render.hpp"
#include "anv1/evolve/genome_io.hpp"
#include "anv1/tasks/flappy_task.hpp"
#include "cli.hpp"
#include "folder_lock.hpp"
#include "flappy.hpp"
#include "flappy_run.hpp"

namespace anv1::cli {

FlappyConfig check_flappy_play(const FlappyPlayOptions& o) {
  const FlappyConfig game = flappy_game_config(o.max_frames);
  // Values only the command takes (render_flappy checks its scale too, but once the video is open).
  require_at_least("--generation", o.generation, 0);
  require_in("--scale", o.scale, 1, kFlappyMaxScale);
  if (!o.video.empty() && !o.frames.empty()) throw UsageError("give --video FILE or --frames DIR, not both");
  return game;
}

namespace {

// For DIR/champion.genome of a finished training run: the options with the run's seed, max frames and
// champion generation where the command line gave none, and where they came from ("" when nothing did).
std::string champion_game(FlappyPlayOptions& o) {
  namespace fs = std::filesystem;
  const fs::path genome(o.genome), dir = genome.parent_path();
  if (genome.filename() != "champion.genome") return "";
  std::error_code ec;
  if (!fs::is_regular_file(dir / "config.json", ec) || !fs::is_regular_file(dir / "summary.json", ec)) return "";
  try {
    const nlohmann::json config = read_json(dir / "config.json"), summary = read_json(dir / "summary.json");
    if (config.value("command", "") != "flappy train") return "";
    if (!o.given.count("--seed")) o.seed = config.at("seed").get<std::uint64_t>();
    if (!o.given.count("--max-frames")) o.max_frames = config.at("max_frames").get<int>();
    if (!o.given.count("--generation")) o.generation = summary.at("champion_generation").get<int>();
  } catch (const std::exception& e) {
    throw UsageError("cannot read the run of '" + o.genome + "' (give --seed and --generation): " + e.what());
  }
  return o.given.count("--seed") && o.given.count("--max-frames") && o.given.count("--generation")
             ? ""
             : (dir / "summary.json").string();
}

}  // namespace

nlohmann::json run_flappy_play(const FlappyPlayOptions& given) {
  namespace fs = std::filesystem;
  FlappyPlayOptions o = given;
  const std::string game_from = champion_game(o);
  const FlappyConfig game = check_flappy_play(o);
  GenomeFile g;
  try {
    g = load_genome(o.genome);
  } catch (const std::exception& e) {
    throw UsageError(e.what());  // a missing, corrupted or foreign file is bad input
  }
  if (g.shape.inputs() != 3 || g.shape.outputs() != 1)
    throw UsageError("genome '" + o.genome + "' is a " + g.shape.describe() +
                     " net; a Flappy policy has 3 inputs and 1 output");
  if (!o.video.empty()) check_new_file(o.video, "--video", ".avi");  // the one container the recorder writes
  std::shared_ptr<FolderLock> frames_lock;
  if (!o.frames.empty()) frames_lock = lock_new_folder(o.frames, "--frames");

  std::unique_ptr<FlappyRecorder> rec;
  if (!o.video.empty()) rec = std::make_unique<FlappyRecorder>(o.video, FlappyRecorder::Kind::Video);
  if (!o.frames.empty()) rec = std::make_unique<FlappyRecorder>(o.frames, FlappyRecorder::Kind::Frames);
  FlappyOverlay overlay{o.generation, "seed " + std::to_string(o.seed) + "  " + g.shape.describe()};
  const std::uint64_t pipe_seed = FlappyTask::pipe_seed(o.seed, o.generation);
  FlappyOutcome out = play_flappy(game, g.shape, {g.genome.data()}, pipe_seed, [&](const FlappyGame& gm) {
    if (rec) rec->write(render_flappy(gm, overlay, o.scale));
  });
  if (rec) rec->close();
  nlohmann::json j = {{"genome", o.genome},
                      {"network", g.shape.describe()},
                      {"seed", o.seed},
                      {"generation", o.generation},
                      {"pipes", out.pipes[0]},
                      {"frames", out.frames[0]},
                      {"fitness", out.fitness[0]},
                      {"death", flappy_death_name(out.deaths[0])},
                      {"frame_cap_reached", out.deaths[0] == FlappyDeath::None}};
  if (!game_from.empty()) j["game_from"] = game_from;
  if (rec) j["rendered_frames"] = rec->frames();
  if (!o.video.empty()) j["video"] = o.video;
  if (!o.frames.empty()) j["frames_dir"] = o.frames;
  if (!o.quiet) std::printf("%s\n", j.dump().c_str());
  return j;
}

}  // namespace anv1::cli
