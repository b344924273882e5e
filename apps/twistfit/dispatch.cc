#include "dispatch.h"

#include <limits.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

namespace twistfit::cli {
namespace {

// Every command ../shared/docs/cli.md names: one missing from the table is "not in this build".
constexpr std::string_view kDocumented[] = {"predict", "inspect", "convert", "fit", "slip", "batch", "merge", "dem"};

const Command* Find(std::span<const Command> commands, std::string_view name) {
  for (const auto& c : commands)
    if (c.name == name) return &c;
  return nullptr;
}

std::string CommandList(std::span<const Command> commands) {
  std::size_t w = 0;
  for (const auto& c : commands) w = std::max(w, c.name.size());
  std::string out = "usage: twistfit COMMAND [options]    ('twistfit help COMMAND' lists its options)\n\ncommands:\n";
  for (const auto& c : commands)
    out += "  " + std::string(c.name) + std::string(w + 2 - c.name.size(), ' ') + std::string(c.summary) + "\n";
  return out;
}

int UnknownCommand(std::span<const Command> commands, const std::string& name) {
  std::string msg;
  if (std::find(std::begin(kDocumented), std::end(kDocumented), name) != std::end(kDocumented)) {
    msg = "command '" + name + "' is not in this build of twistfit";
  } else {
    std::vector<std::string_view> names;
    for (const auto& c : commands) names.push_back(c.name);
    const std::string_view near = ClosestName(name, names);
    msg = "unknown command '" + name + "'" + (near.empty() ? "" : "; did you mean '" + std::string(near) + "'?");
  }
  std::fprintf(stderr, "twistfit: error: %s\n\n%s", msg.c_str(), CommandList(commands).c_str());
  return 2;
}

bool StartsWith(const std::string& s, std::string_view p) { return s.compare(0, p.size(), p) == 0; }
bool EndsWith(const std::string& s, std::string_view p) {
  return s.size() >= p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
}

// The option's help text with a lower-case first letter, after ": " (or nothing).
std::string What(const CLI::Option* o) {
  if (!o || o->get_description().empty()) return "";
  std::string d = o->get_description();
  d[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(d[0])));
  return ": " + d;
}

std::string UnknownOption(CLI::App& sub, const std::string& arg) {
  if (!StartsWith(arg, "-")) return "unexpected argument '" + arg + "'";
  const std::string name = arg.substr(0, arg.find('='));
  std::vector<std::string> longs;
  for (const CLI::Option* o : sub.get_options())
    for (const auto& l : o->get_lnames()) longs.push_back("--" + l);
  const std::vector<std::string_view> views(longs.begin(), longs.end());
  const std::string_view near = ClosestName(name, views);
  return "unknown option '" + name + "'" + (near.empty() ? "" : "; did you mean '" + std::string(near) + "'?");
}

// CLI11 2.1's messages (CLI/Error.hpp) as sentences a person can act on; any other text is kept.
std::string Plain(const CLI::ParseError& e, CLI::App& sub) {
  const std::string msg = e.what();
  const std::string cmd = sub.get_name();
  if (dynamic_cast<const CLI::RequiredError*>(&e) && EndsWith(msg, " is required")) {
    const std::string name = msg.substr(0, msg.size() - 12);
    const CLI::Option* o = sub.get_option_no_throw(name);
    if (o && o->get_lnames().empty() && o->get_snames().empty()) {  // the positional: files
      return "no input file given; usage: twistfit " + cmd + (o->get_items_expected_max() > 1 ? " FILE..." : " FILE") +
             " [options]";
    }
    return name + " is required" + What(o);
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
    const auto colon = msg.find(": ");
    const std::string name = msg.substr(0, colon);
    const std::string rest = colon == std::string::npos ? "" : msg.substr(colon + 2);
    if (StartsWith(rest, "At Most 1 required but received "))
      return name + " was given " + rest.substr(32) + " times; give it once";
    if (EndsWith(rest, " missing")) return name + " needs a value" + What(sub.get_option_no_throw(name));
  }
  if (dynamic_cast<const CLI::ConversionError*>(&e) && StartsWith(msg, "Could not convert: ")) {
    const std::string body = msg.substr(19);
    const auto eq = body.find(" = ");
    if (eq != std::string::npos) {
      const std::string name = body.substr(0, eq);
      const CLI::Option* o = sub.get_option_no_throw(name);
      const std::string type = o ? o->get_type_name() : "";
      const std::string want = type == "INT" || type == "UINT" ? "a whole number" : type == "FLOAT" ? "a number" : "a valid value";
      return name + ": expected " + want + ", found \"" + body.substr(eq + 3) + "\"";
    }
  }
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    // "The following argument(s) was/were not expected: A B" lists them in reverse order.
    const auto colon = msg.find(": ");
    std::vector<std::string> args;
    for (std::size_t i = colon + 2; colon != std::string::npos && i <= msg.size();) {
      const auto sp = std::min(msg.find(' ', i), msg.size());
      if (sp > i) args.push_back(msg.substr(i, sp - i));
      i = sp + 1;
    }
    std::reverse(args.begin(), args.end());
    std::string out;
    for (const auto& a : args) out += (out.empty() ? "" : "; ") + UnknownOption(sub, a);
    if (!out.empty()) return out;
  }
  return msg;
}

// The i-th path of twistfit-solver (i = 0, 1) into buf: beside this executable (the build tree),
// then at TWISTFIT_SOLVER_FROM_BINDIR relative to it (an installed tree: ../libexec/twistfit).
// False when this executable's own path cannot be read or the path does not fit. Plain C, no
// allocation: the front's constructor runs it before the C++ runtime is set up (main.cc).
bool SolverPath(int i, char (&buf)[PATH_MAX]) {
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf);
  if (n <= 0 || n >= static_cast<ssize_t>(sizeof buf)) return false;
  buf[n] = '\0';
  char* slash = std::strrchr(buf, '/');
  if (!slash) return false;
  slash[1] = '\0';
  const std::size_t used = static_cast<std::size_t>(slash + 1 - buf);
  const int m = std::snprintf(slash + 1, sizeof buf - used, "%s%s", i == 0 ? "" : TWISTFIT_SOLVER_FROM_BINDIR "/",
                              TWISTFIT_SOLVER_NAME);
  return m > 0 && static_cast<std::size_t>(m) < sizeof buf - used;
}

// Replaces this process by the solver with the same argv; returns only when no path can be run.
void ExecSolverQuietly(char** argv) {
  char path[PATH_MAX];
  for (int i = 0; i < 2; ++i)
    if (SolverPath(i, path)) ::execv(path, argv);
}

// A command whose setup is not in this executable (command_table.h): the same argv, executed by
// twistfit-solver. Returns only when it cannot be run: the message names the paths tried, exit 2.
int ExecSolver(const Command& cmd, char** argv) {
  std::string why;
  char path[PATH_MAX];
  for (int i = 0; i < 2; ++i) {
    if (!SolverPath(i, path)) {
      why = "cannot find this executable's own path (/proc/self/exe)";
      break;
    }
    ::execv(path, argv);  // replaces this process; returns only on failure
    why += (why.empty() ? "" : ", ") + std::filesystem::path(path).lexically_normal().string() + " (" +
           std::strerror(errno) + ")";
  }
  std::fprintf(stderr, "twistfit: error: command '%s' runs in the executable %s, which cannot be run: %s\n",
               std::string(cmd.name).c_str(), TWISTFIT_SOLVER_NAME, why.c_str());
  return 2;
}

int RunOne(const Command& cmd, int argc, char** argv) {
  CLI::App app{"twistfit: torsion of fruit in contact -> DEM contact parameters", "twistfit"};
  app.require_subcommand(1);
  CLI::App* sub = app.add_subcommand(std::string(cmd.name), std::string(cmd.summary));
  sub->set_version_flag("--version", "twistfit " TWISTFIT_VERSION);
  int exit_code = 0;
  cmd.setup(sub, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "twistfit: error: %s\ntwistfit: 'twistfit help %s' lists its options\n", Plain(e, *sub).c_str(),
                 sub->get_name().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twistfit: error: %s\n", e.what());
    return 2;
  }
  return exit_code;
}

int Help(std::span<const Command> commands, const std::string& name, char** argv) {
  const Command* cmd = Find(commands, name);
  if (!cmd) return UnknownCommand(commands, name);
  if (!cmd->setup) return ExecSolver(*cmd, argv);
  CLI::App app{"", "twistfit"};
  CLI::App* sub = app.add_subcommand(std::string(cmd->name), std::string(cmd->summary));
  sub->set_version_flag("--version", "twistfit " TWISTFIT_VERSION);
  int unused = 0;
  cmd->setup(sub, &unused);
  std::fputs(sub->help("twistfit").c_str(), stdout);
  return 0;
}

}  // namespace

std::string_view ClosestName(std::string_view word, const std::vector<std::string_view>& candidates) {
  std::string_view best;
  std::size_t best_d = std::max<std::size_t>(1, word.size() / 3) + 1;
  for (const auto c : candidates) {
    if (!word.empty() && c.size() > word.size() && c.substr(0, word.size()) == word) return c;
    // Optimal string alignment distance (Damerau-Levenshtein without repeated edits of a substring).
    const std::size_t n = word.size(), m = c.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i)
      for (std::size_t j = 1; j <= m; ++j) {
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (word[i - 1] != c[j - 1])});
        if (i > 1 && j > 1 && word[i - 1] == c[j - 2] && word[i - 2] == c[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    if (d[n][m] < best_d) best_d = d[n][m], best = c;
  }
  return best;
}

void ExecSolverIfElsewhere(std::span<const Command> commands, int argc, char** argv) {
  if (argc < 2) return;
  const std::string_view first = argv[1];
  const Command* cmd = Find(commands, first == "help" && argc == 3 ? std::string_view(argv[2]) : first);
  if (cmd && !cmd->setup) ExecSolverQuietly(argv);
}

int RunCommandLine(std::span<const Command> commands, int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::fprintf(stderr, "twistfit: error: no command given\n\n%s", CommandList(commands).c_str());
    return 2;
  }
  const std::string& first = args[0];
  if (first == "--version") {
    std::puts("twistfit " TWISTFIT_VERSION);
    return 0;
  }
  if (first == "--help" || first == "-h" || (first == "help" && args.size() == 1)) {
    std::fputs(CommandList(commands).c_str(), stdout);
    return 0;
  }
  if (first == "help") {
    if (args.size() > 2) {
      std::fprintf(stderr, "twistfit: error: 'twistfit help' takes one command, found %zu words\n", args.size() - 1);
      return 2;
    }
    return Help(commands, args[1], argv);
  }
  if (StartsWith(first, "-")) {
    std::fprintf(stderr, "twistfit: error: unknown option '%s' before the command\n\n%s", first.c_str(),
                 CommandList(commands).c_str());
    return 2;
  }
  const Command* cmd = Find(commands, first);
  if (!cmd) return UnknownCommand(commands, first);
  if (!cmd->setup) return ExecSolver(*cmd, argv);
  return RunOne(*cmd, argc, argv);
}

}  // namespace twistfit::cli
