#include "summary.hpp"

#include <cctype>
#include <chrono>

#include "cli.hpp"

namespace anv1::cli {

namespace {

std::string& recorded_line() {
  static std::string line = "anv1";
  return line;
}

std::chrono::steady_clock::time_point& started() {
  static std::chrono::steady_clock::time_point t = std::chrono::steady_clock::now();
  return t;
}

// A word that a shell reads back as it is needs no quotes.
bool plain_word(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || std::string("-_./=:,+@%").find(c) != std::string::npos))
      return false;
  return true;
}

}  // namespace

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void set_command_line(int argc, char** argv) {
  started() = std::chrono::steady_clock::now();
  // Credentials are never stored: a token's value is recorded as "<hidden>".
  auto secret = [](const std::string& flag) { return flag == "--auth-token" || flag == "--token"; };
  std::string line = "anv1";
  for (int i = 1; i < argc; ++i) {
    std::string word = argv[i];
    const std::size_t eq = word.find('=');
    if (eq != std::string::npos && secret(word.substr(0, eq))) word = word.substr(0, eq) + "=<hidden>";
    else if (i > 1 && secret(argv[i - 1])) word = "<hidden>";
    line += " " + (plain_word(word) ? word : shell_quoted(word));
  }
  recorded_line() = line;
}

const std::string& command_line() { return recorded_line(); }

double seconds_since_start() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started()).count();
}

nlohmann::json summary_header(const SummaryHeader& h) {
  return {{"command", h.command},         {"command_line", command_line()}, {"version", version()},
          {"seeds", h.seeds},             {"population", h.population},     {"threads", h.threads},
          {"seconds", seconds_since_start()}, {"mpi", h.mpi}};
}

}  // namespace anv1::cli
