// twistfit/common/names.h — one spelling per enumerator, and one way to split a list option.
//
// Contract: a registry is a table of {value, name} pairs (constexpr, in the order the names are
// listed in messages). NameOf(table, v) is the printed name ("?" for a value not in the table),
// ValueOf(table, name) the parse (exact, case-sensitive match; nullopt otherwise), and
// JoinNames(table, ", ", " or ") the list for messages ("exact, fast, lubkin or series") or
// JoinNames(table, "|") for help texts ("exact|fast|lubkin|series"). ParseName(table, text,
// "evaluator") is ValueOf for an option's value: the value, or UsageError "--evaluator: expected
// exact, fast, lubkin or series, found \"x\"". So a parser, a printer and the messages cannot
// disagree; a registry's header declares only its table (and a printer if it likes), no parser
// of its own.
// SpeltAs(table, v, "name") is v == ValueOf(table, "name") for a name in the table, else
// std::logic_error (a misspelt comparison fails loudly).
// SplitList("a,b,,c") = {"a", "b", "", "c"}: every item, empty ones included (the caller says
// what an empty item means); SplitList("") = {""}. Views into `text`.
#pragma once

#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "twistfit/common/error.h"

namespace twistfit {

template <class E>
struct Named {
  E value;
  std::string_view name;
};

template <class E>
constexpr std::string_view NameOf(std::span<const Named<E>> table, E value) {
  for (const auto& n : table)
    if (n.value == value) return n.name;
  return "?";
}

template <class E>
constexpr std::optional<E> ValueOf(std::span<const Named<E>> table, std::string_view name) {
  for (const auto& n : table)
    if (n.name == name) return n.value;
  return std::nullopt;
}

// The names joined by `sep`, the last two by `last_sep` (default: `sep`).
template <class E>
std::string JoinNames(std::span<const Named<E>> table, std::string_view sep,
                      std::optional<std::string_view> last_sep = std::nullopt) {
  std::string out;
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (i > 0) out += (i + 1 == table.size() && last_sep) ? *last_sep : sep;
    out += table[i].name;
  }
  return out;
}

// The value named `text`; else UsageError "--OPTION: expected a, b or c, found \"text\"".
template <class E>
E ParseName(std::span<const Named<E>> table, std::string_view text, std::string_view option) {
  if (const auto v = ValueOf<E>(table, text)) return *v;
  throw UsageError("--" + std::string(option) + ": expected " + JoinNames<E>(table, ", ", " or ") + ", found \"" +
                   std::string(text) + "\"");
}

// v == the value spelt `name`, for an enum's operator== against a spelling (tests, studies): a
// spelling not in the table is std::logic_error, so a typo cannot compare unequal silently.
template <class E>
bool SpeltAs(std::span<const Named<E>> table, E value, std::string_view name) {
  const auto v = ValueOf<E>(table, name);
  if (!v) throw std::logic_error("\"" + std::string(name) + "\" is not one of " + JoinNames<E>(table, ", "));
  return *v == value;
}

std::vector<std::string_view> SplitList(std::string_view text, char sep = ',');

}  // namespace twistfit
