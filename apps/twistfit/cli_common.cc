#include "cli_common.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "twistfit/common/atomic_file.h"
#include "twistfit/common/error.h"

namespace twistfit::cli {
namespace {

bool OnPath(const std::string& program) {
  const char* env = std::getenv("PATH");
  const std::string path = env ? env : "";
  for (std::size_t start = 0; start <= path.size();) {
    const auto colon = std::min(path.find(':', start), path.size());
    const std::string dir = colon > start ? path.substr(start, colon - start) : ".";
    if (::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
    start = colon + 1;
  }
  return false;
}

void CheckOne(const OutputPath& o) {
  namespace fs = std::filesystem;
  const std::string where = std::string(o.option) + " " + o.path + ": ";
  if (o.path == "-") {
    if (!o.stdout_ok)
      throw UsageError(std::string(o.option) + " -: this output cannot go to stdout; give a file name");
    return;
  }
  std::error_code ec;
  if (fs::is_directory(o.path, ec)) throw UsageError(where + "is a directory; give a file name");
  const fs::path parent = fs::path(o.path).parent_path();
  const fs::path dir = parent.empty() ? fs::path(".") : parent;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) throw UsageError(where + "the directory \"" + dir.string() + "\" does not exist");
  if (!fs::is_directory(st)) throw UsageError(where + "\"" + dir.string() + "\" is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw UsageError(where + "the directory \"" + dir.string() + "\" is not writable");
  if (o.program && !OnPath(o.program))
    throw UsageError(std::string(o.option) + " needs " + o.program + ", which is not on PATH (install it, or leave out " +
                     std::string(o.option) + ")");
}

}  // namespace

void CheckOutputPaths(std::initializer_list<OutputPath> outputs) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, std::string_view>> seen;  // (normalised path, option)
  for (const OutputPath& o : outputs) {
    if (o.path.empty()) continue;
    CheckOne(o);
    std::error_code ec;
    const std::string key = o.path == "-" ? "-" : fs::weakly_canonical(fs::absolute(o.path), ec).string();
    for (const auto& [k, opt] : seen)
      if (k == key)
        throw UsageError(std::string(opt) + " and " + std::string(o.option) +
                         (key == "-" ? " both write to stdout; send one of them to a file"
                                     : " name the same file \"" + o.path + "\"; give each its own"));
    seen.emplace_back(key, o.option);
  }
}

void WriteOutput(const std::string& path, std::string_view content) {
  if (path.empty() || path == "-") {
    std::fwrite(content.data(), 1, content.size(), stdout);
    std::fflush(stdout);
    return;
  }
  WriteFileAtomically(path, content);
}

}  // namespace twistfit::cli
