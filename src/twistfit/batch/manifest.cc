#include "twistfit/batch/manifest.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>

#include "twistfit/batch/sha256.h"
#include "twistfit/common/error.h"

namespace twistfit::batch {
namespace {

namespace fs = std::filesystem;

struct Row {
  std::uint64_t line = 0;
  std::vector<std::string> cells;
};

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// RFC 4180 rows of comma-separated cells; a quoted cell may hold commas, "" and line breaks.
std::vector<Row> SplitRows(const std::string& text, const std::string& path) {
  std::vector<Row> rows;
  Row row;
  std::string cell;
  std::uint64_t line = 1, quote_line = 0;
  bool quoted = false, was_quoted = false, at_start = true;
  auto end_cell = [&] {
    row.cells.push_back(was_quoted ? cell : Trim(cell));
    cell.clear(), was_quoted = false, at_start = true;
  };
  auto end_row = [&] {
    end_cell();
    const bool blank = row.cells.size() == 1 && row.cells[0].empty();
    const bool comment = !row.cells.empty() && !row.cells[0].empty() && row.cells[0][0] == '#';
    if (!blank && !comment) rows.push_back(row);
    row = Row{};
  };
  std::size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (row.line == 0) row.line = line;
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') cell += '"', ++i;
      else if (c == '"') quoted = false;
      else cell += c, line += c == '\n';
      continue;
    }
    if (c == '"' && at_start && Trim(cell).empty()) {
      quoted = was_quoted = true, quote_line = line, cell.clear(), at_start = false;
    } else if (c == ',') {
      end_cell();
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      end_row();
      ++line;
    } else if (was_quoted && c != ' ' && c != '\t') {
      throw InputError({path, line, row.cells.size() + 1}, "expected ',' or the end of the line after a closing quote, found '" +
                                                             std::string(1, c) + "'");
    } else {
      cell += c, at_start = false;
    }
  }
  if (quoted) throw InputError({path, quote_line, row.cells.size() + 1}, "a quoted cell is never closed");
  if (row.line != 0) end_row();
  return rows;
}

void CheckUtf8(const std::string& text, const std::string& path) {
  const std::size_t bad = FirstNonUtf8(text);
  if (bad == std::string_view::npos) return;
  const std::size_t line_start = text.rfind('\n', bad == 0 ? 0 : bad - 1);
  const std::size_t from = line_start == std::string::npos || bad == 0 ? 0 : line_start + 1;
  char byte[8];
  std::snprintf(byte, sizeof byte, "0x%02X", unsigned(static_cast<unsigned char>(text[bad])));
  throw InputError({path, 1 + std::uint64_t(std::count(text.begin(), text.begin() + std::ptrdiff_t(bad), '\n')), bad - from + 1},
                   std::string("expected UTF-8 text, found the byte ") + byte + " (save the manifest as UTF-8)");
}

bool IsOption(const SampleCommand& command, const std::string& name) {
  for (const auto& o : command.options())
    if (o.name == name) return true;
  return false;
}

std::string OptionList(const SampleCommand& command) {
  std::string s;
  for (const auto& o : command.options()) s += (s.empty() ? "" : ", ") + o.name;
  return s;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "cannot open the manifest");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

Manifest ReadManifest(const std::string& path, const SampleCommand& command) {
  const std::string text = ReadText(path);
  CheckUtf8(text, path);
  const std::vector<Row> rows = SplitRows(text, path);
  if (rows.empty()) throw InputError({path, 0, 0}, "expected a header row (sample,file,...), found an empty manifest");
  const Row& header = rows[0];
  int sample_col = -1, file_col = -1, group_col = -1;
  std::set<std::string> seen;
  for (std::size_t c = 0; c < header.cells.size(); ++c) {
    const std::string& name = header.cells[c];
    const Location at{path, header.line, c + 1};
    if (!seen.insert(name).second) throw InputError(at, "column \"" + name + "\" is named twice");
    if (name == "sample") sample_col = int(c);
    else if (name == "file") file_col = int(c);
    else if (name == "group") group_col = int(c);
    else if (!IsOption(command, name))
      throw InputError(at, "unknown column \"" + name + "\"; expected sample, file, group or an option of " +
                               std::string(command.name()) + ": " + OptionList(command));
  }
  if (sample_col < 0 || file_col < 0)
    throw InputError({path, header.line, 0}, std::string("expected the columns sample and file, found no ") +
                                                 (file_col < 0 ? "file" : "sample") + " column");
  Manifest m;
  m.source = path;
  const fs::path base = fs::path(path).parent_path();
  std::set<std::string> names;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const Row& row = rows[r];
    if (row.cells.size() > header.cells.size())
      throw InputError({path, row.line, header.cells.size() + 1},
                       "expected " + std::to_string(header.cells.size()) + " cells as in the header, found " +
                           std::to_string(row.cells.size()));
    auto cell = [&](int c) { return c >= 0 && std::size_t(c) < row.cells.size() ? row.cells[c] : std::string(); };
    SampleSpec s;
    s.index = m.samples.size();
    s.line = row.line;
    s.sample = cell(sample_col);
    s.file = cell(file_col);
    s.group = cell(group_col);
    if (s.sample.empty()) throw InputError({path, row.line, std::size_t(sample_col) + 1}, "expected a sample name, found an empty cell");
    if (s.file.empty()) throw InputError({path, row.line, std::size_t(file_col) + 1}, "expected a file, found an empty cell");
    if (!names.insert(s.sample).second)
      throw InputError({path, row.line, std::size_t(sample_col) + 1}, "sample \"" + s.sample + "\" is named twice");
    s.path = fs::path(s.file).is_absolute() ? s.file : (base / s.file).string();
    for (std::size_t c = 0; c < row.cells.size(); ++c)
      if (int(c) != sample_col && int(c) != file_col && int(c) != group_col && !row.cells[c].empty())
        s.options.emplace_back(header.cells[c], row.cells[c]);
    std::sort(s.options.begin(), s.options.end());
    m.samples.push_back(std::move(s));
  }
  return m;
}

Manifest ScanDirectory(const std::string& dir, const std::string& rule, const std::string& exclude) {
  if (rule != "dir" && rule != "prefix" && rule != "none")
    throw UsageError("--group-by: expected " + std::string(kGroupRules) + ", found \"" + rule + "\"");
  std::error_code ec;
  const fs::path root(dir);
  const fs::path skip = exclude.empty() ? fs::path() : fs::weakly_canonical(exclude, ec);
  std::vector<std::string> files;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path& p = it->path();
    const std::string name = p.filename().string();
    if (!name.empty() && name[0] == '.') {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (it->is_directory()) {
      std::error_code e2;
      if (!skip.empty() && fs::weakly_canonical(p, e2) == skip) it.disable_recursion_pending();
      continue;
    }
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (it->is_regular_file() && (ext == ".txt" || ext == ".csv" || ext == ".tsv" || ext == ".dat")) {
      std::string rel = fs::relative(p, root).generic_string();
      if (FirstNonUtf8(rel) != std::string_view::npos)  // the sample and group names come from it
        throw InputError({p.string(), 0, 0}, "expected a file name in UTF-8 (it names the sample); rename it or use a manifest");
      files.push_back(std::move(rel));
    }
  }
  if (ec) throw InputError({dir, 0, 0}, "cannot read the directory: " + ec.message());
  std::sort(files.begin(), files.end());
  Manifest m;
  m.source = dir;
  std::set<std::string> names;
  for (const std::string& rel : files) {
    SampleSpec s;
    s.index = m.samples.size();
    s.file = rel;
    s.path = (root / rel).string();
    s.sample = fs::path(rel).replace_extension().generic_string();
    const std::string stem = fs::path(rel).filename().string();
    if (rule == "dir" && rel.find('/') != std::string::npos) s.group = rel.substr(0, rel.find('/'));
    if (rule == "prefix" && stem.find('_') != std::string::npos) s.group = stem.substr(0, stem.find('_'));
    if (!names.insert(s.sample).second)
      throw InputError({s.path, 0, 0}, "sample \"" + s.sample + "\" twice (files differing only in their extension); use a manifest");
    m.samples.push_back(std::move(s));
  }
  return m;
}

std::vector<SampleSpec> Shard(const std::vector<SampleSpec>& samples, std::size_t k, std::size_t n) {
  std::vector<SampleSpec> out;
  for (const auto& s : samples)
    if (s.index % n == k - 1) out.push_back(s);
  return out;
}

std::string ManifestId(const std::vector<SampleSpec>& samples, const std::string& command, const OptionSet& defaults) {
  Sha256 h;
  auto put = [&h](const std::string& s) {
    h.Update(std::to_string(s.size()) + ":");
    h.Update(s);
  };
  put(command);
  put(CanonicalText(defaults));
  for (const auto& s : samples) {
    put(s.sample), put(s.group), put(s.file);
    put(CanonicalText(s.options));
  }
  return h.HexDigest();
}

}  // namespace twistfit::batch
