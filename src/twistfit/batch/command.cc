#include "twistfit/batch/command.h"

#include <algorithm>

namespace twistfit::batch {
const std::vector<const SampleCommand*>& AllCommands() {
  static const std::vector<const SampleCommand*> commands = {&FitCommand(), &SlipCommand()};
  return commands;
}

std::vector<OptionSpec> AllOptionSpecs() {
  std::vector<OptionSpec> out;
  for (const SampleCommand* c : AllCommands())
    for (const OptionSpec& o : c->options())
      if (std::none_of(out.begin(), out.end(), [&](const OptionSpec& e) { return e.name == o.name; })) out.push_back(o);
  return out;
}

OptionSet Override(const OptionSet& base, const OptionSet& over) {
  OptionSet out = base;
  for (const auto& [k, v] : over) {
    const auto it = std::find_if(out.begin(), out.end(), [&](const auto& e) { return e.first == k; });
    if (it != out.end()) it->second = v;
    else out.emplace_back(k, v);
  }
  std::erase_if(out, [](const auto& e) { return e.second.empty(); });
  std::sort(out.begin(), out.end());
  return out;
}

std::string CanonicalText(const OptionSet& o) {
  std::string s;
  for (const auto& [k, v] : o) s += k + "=" + v + "\n";
  return s;
}

const SampleCommand* FindCommand(std::string_view name) {
  for (const SampleCommand* c : AllCommands())
    if (c->name() == name) return c;
  return nullptr;
}

std::string CommandNames() {
  std::string s;
  for (const SampleCommand* c : AllCommands()) s += (s.empty() ? "" : ", ") + std::string(c->name());
  return s;
}

}  // namespace twistfit::batch
