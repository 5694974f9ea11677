// anv1: the command-line front end. Parsing and error reporting live here; each subcommand's work is
// plain library code called from its own file.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "anv1/core/binary.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/imageio.hpp"
#include "anv1/locnet/locnet.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "mpi_run.hpp"
#include "summary.hpp"

namespace {

// CLI11's messages may span lines; users and scripts get one line on stderr.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  // Errors are one line each: OpenCV's own log would add its lines before them.
  anv1::silence_opencv_log();
  anv1::cli::set_command_line(argc, argv);
  CLI::App app{"anv1: Accelerated Neuroevolution for robot learning (Aly & Dugan), as a library and CLI"};
  app.name("anv1");
  app.set_version_flag("--version", "anv1 " + anv1::cli::version());
  app.require_subcommand(1);
  app.fallthrough(false);

  using namespace anv1::cli;
  setup_flappy(app);
  setup_dataset(app);
  setup_locnet(app);
  setup_center(app);
  setup_lifelong(app);
  setup_track(app);
  setup_nao(app);
  setup_reproduce(app);

  // Under `mpirun ... --mpi` only rank 0 speaks; every rank exits with the same code (mpi_finish).
  const bool silent = silent_rank(argc, argv);
  auto fail = [silent](int code, const std::string& message) {
    if (!silent) std::fprintf(stderr, "anv1: error: %s\n", one_line(message).c_str());
    return mpi_finish(code);
  };
  if (const std::string why = mpirun_without_mpi(argc, argv); !why.empty()) return fail(2, why);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return silent ? 0 : app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return silent ? 0 : app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return silent ? 0 : app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::vector<std::string> args(argv + 1, argv + argc);
    return fail(2, parse_error_message(app, e, args));
  } catch (const UsageError& e) {
    return fail(2, e.what());
  } catch (const anv1::ConfigError& e) {
    // A value out of range (under the user's flag: see naming_flags) is bad usage too. Any other
    // std::invalid_argument is a broken invariant inside anv1: a failure at run time (1).
    return fail(2, e.what());
  } catch (const anv1::locnet::ModelCardError& e) {
    // A model card that is not one (malformed, a field wrong) is bad input; a model that cannot run is not.
    return fail(2, e.what());
  } catch (const anv1::FormatError& e) {
    // A genome, checkpoint or state file that is missing, corrupted, foreign or inconsistent is bad
    // input, wherever a command reads it (a run folder, a comparison's per-seed runs, --genome).
    return fail(2, e.what());
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
  return mpi_finish(0);
}
