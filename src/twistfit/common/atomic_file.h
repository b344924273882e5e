// twistfit/common/atomic_file.h — write-then-rename output files.
//
// Contract: WriteFileAtomically(path, content) writes to "path.tmp.<pid>" in the same directory,
// flushes, then renames over `path`, so a reader never sees a half-written file and a failed
// run leaves no output behind. Throws std::runtime_error naming the path on any failure
// (and removes the temporary file).
// A path that exists and is not a regular file (/dev/null, /dev/stdout, a FIFO) is written
// directly: renaming a temporary file over it would replace the device with a regular file
// (as root, `-o /dev/null` did exactly that to the machine's /dev/null).
//
// AtomicFile is the streaming form, for outputs too large to hold in memory (a batch's
// summaries): Write() appends to the temporary file, Commit() flushes and renames; destroyed
// without Commit() (an exception, an early return) it removes the temporary file.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace twistfit {

void WriteFileAtomically(const std::string& path, std::string_view content);

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // throws std::runtime_error when it cannot open
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void Write(std::string_view bytes);  // throws std::runtime_error on a write error
  void Commit();                       // flush, close, rename over the path

 private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
  bool direct_ = false;  // path_ is a device or FIFO: no temporary file, no rename
};

}  // namespace twistfit
