// anv1: the command-line front end. Parsing and error reporting live here; each subcommand's work is
// plain library code called from its own file.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "anv1/imageio.hpp"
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
  } catch (const std::exception& e) {
    // Bad usage or bad input is 2: a refused flag, a value out of range (under the user's flag: see
    // naming_flags), a model card that is not one, a genome, checkpoint or state file that is missing,
    // corrupted, foreign or inconsistent, wherever a command reads it; a rank's refusal of the same.
    // Anything else (a broken invariant inside anv1 included) is a failure at run time: 1.
    return fail(is_bad_input(e) ? 2 : 1, e.what());
  }
  return mpi_finish(0);
}
