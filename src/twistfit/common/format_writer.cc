#include "twistfit/common/format_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace twistfit {

namespace {
[[noreturn]] void SpoolError(const char* what) {
  throw std::runtime_error(std::string("stdout: ") + what + " the temporary file that holds the output: " +
                           std::strerror(errno));
}

// An unnamed file in $TMPDIR (or /tmp): gone when closed, whatever happens.
int OpenSpool() {
  const char* env = std::getenv("TMPDIR");
  const std::string dir = env && *env ? env : "/tmp";
  int fd = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd < 0) {  // a file system without O_TMPFILE
    std::string name = dir + "/twistfit.XXXXXX";
    fd = ::mkostemp(name.data(), O_CLOEXEC);
    if (fd >= 0) ::unlink(name.c_str());
  }
  if (fd < 0) SpoolError("cannot create");
  return fd;
}

void WriteAll(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) SpoolError("cannot write");
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}
}  // namespace

BlockWriter::BlockWriter(const std::string& path, Stdout mode) : buf_(new char[kBlockBytes + kSlack]) {
  end_ = buf_.get();
  limit_ = end_ + kBlockBytes + kSlack;
  if (!path.empty() && path != "-") file_.emplace(path);
  else if (mode == kWholeOutput) spool_ = OpenSpool();
}

BlockWriter::~BlockWriter() {
  if (spool_ >= 0) ::close(spool_);
}

void BlockWriter::PutLarge(std::string_view s) {
  Flush();
  Emit(s);
}

void BlockWriter::Emit(std::string_view s) {
  if (file_) file_->Write(s);
  else if (spool_ >= 0) WriteAll(spool_, s.data(), s.size());
  else std::fwrite(s.data(), 1, s.size(), stdout);
}

void BlockWriter::Flush() {
  Emit(std::string_view(buf_.get(), static_cast<std::size_t>(end_ - buf_.get())));
  end_ = buf_.get();
}

void BlockWriter::Commit() {
  Flush();
  if (file_) {
    file_->Commit();
    return;
  }
  if (spool_ >= 0) {  // the whole output, now: through the block buffer to stdout
    if (::lseek(spool_, 0, SEEK_SET) != 0) SpoolError("cannot rewind");
    while (true) {
      const ssize_t r = ::read(spool_, buf_.get(), kBlockBytes);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) SpoolError("cannot read");
      if (r == 0) break;
      std::fwrite(buf_.get(), 1, static_cast<std::size_t>(r), stdout);
    }
    ::close(spool_);
    spool_ = -1;
  }
  std::fflush(stdout);
}

}  // namespace twistfit
