// twistfit/common/atomic_file.h — write-then-rename output files.
//
// Contract: WriteFileAtomically(path, content) writes to "path.tmp.<pid>" in the same directory,
// flushes, then renames over `path`, so a reader never sees a half-written file and a failed
// run leaves no output behind. Throws std::runtime_error naming the path on any failure
// (and removes the temporary file).
#pragma once

#include <string>
#include <string_view>

namespace twistfit {

void WriteFileAtomically(const std::string& path, std::string_view content);

}  // namespace twistfit
