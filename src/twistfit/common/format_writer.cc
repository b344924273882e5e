#include "twistfit/common/format_writer.h"

#include <cstdio>
#include <cstring>

namespace twistfit {

namespace {
// Room past a full block, so that one Put of up to this many bytes never splits.
constexpr std::size_t kSlack = 256;
}  // namespace

BlockWriter::BlockWriter(const std::string& path) : buf_(new char[kBlockBytes + kSlack]) {
  end_ = buf_.get();
  limit_ = end_ + kBlockBytes + kSlack;
  if (!path.empty() && path != "-") file_.emplace(path);
}

void BlockWriter::Put(std::string_view s) {
  if (s.size() > kSlack) {
    Flush();
    if (file_) file_->Write(s);
    else std::fwrite(s.data(), 1, s.size(), stdout);
    return;
  }
  Reserve(s.size());
  std::memcpy(end_, s.data(), s.size());
  end_ += s.size();
}

void BlockWriter::Flush() {
  const std::string_view block(buf_.get(), static_cast<std::size_t>(end_ - buf_.get()));
  if (file_) file_->Write(block);
  else std::fwrite(block.data(), 1, block.size(), stdout);
  end_ = buf_.get();
}

void BlockWriter::Commit() {
  Flush();
  if (file_) file_->Commit();
  else std::fflush(stdout);
}

}  // namespace twistfit
