// tests/csv_cells.h — the cells of a CSV text (RFC 4180: quoted cells may hold commas, quotes
// doubled, newlines; a CR outside quotes is dropped), for tests that read the CSV the CLI writes.
#pragma once

#include <string>
#include <vector>

namespace twistfit::testing {

// The cells of a CSV text, row by row ("a,\"b, c\"\n" -> {{"a", "b, c"}}).
inline std::vector<std::vector<std::string>> CsvCells(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, pending = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') cell += '"', ++i;
      else if (c == '"') quoted = false;
      else cell += c;
    } else if (c == '"') {
      quoted = pending = true;
    } else if (c == ',') {
      row.push_back(std::move(cell)), cell.clear(), pending = true;
    } else if (c == '\n') {
      row.push_back(std::move(cell)), cell.clear(), rows.push_back(std::move(row)), row.clear(), pending = false;
    } else if (c != '\r') {
      cell += c, pending = true;
    }
  }
  if (pending) row.push_back(std::move(cell)), rows.push_back(std::move(row));
  return rows;
}

}  // namespace twistfit::testing
