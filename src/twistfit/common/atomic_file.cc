#include "twistfit/common/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>

namespace twistfit {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp." + std::to_string(::getpid())) {
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
    direct_ = true;
    tmp_ = path_;
  }
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) throw std::runtime_error(path_ + ": cannot open for writing");
}

AtomicFile::~AtomicFile() {
  if (f_) {
    std::fclose(f_);
    if (!direct_) std::remove(tmp_.c_str());
  }
}

void AtomicFile::Write(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size()) throw std::runtime_error(path_ + ": write failed");
}

void AtomicFile::Commit() {
  const bool flushed = std::fflush(f_) == 0;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (direct_) {
    if (!flushed || !closed) throw std::runtime_error(path_ + ": write failed");
    return;
  }
  if (!flushed || !closed || std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_.c_str());
    throw std::runtime_error(path_ + ": write failed");
  }
}

void WriteFileAtomically(const std::string& path, std::string_view content) {
  AtomicFile f(path);
  f.Write(content);
  f.Commit();
}

}  // namespace twistfit
