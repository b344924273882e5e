#include "cli_common.h"

#include <cstdio>

#include "twistfit/common/atomic_file.h"

namespace twistfit::cli {

void WriteOutput(const std::string& path, std::string_view content) {
  if (path.empty() || path == "-") {
    std::fwrite(content.data(), 1, content.size(), stdout);
    std::fflush(stdout);
    return;
  }
  WriteFileAtomically(path, content);
}

}  // namespace twistfit::cli
