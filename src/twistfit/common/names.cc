#include "twistfit/common/names.h"

namespace twistfit {

std::vector<std::string_view> SplitList(std::string_view text, char sep) {
  std::vector<std::string_view> items;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(sep, start);
    items.push_back(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) return items;
    start = end + 1;
  }
}

}  // namespace twistfit
