// twistfit/io/reader.h — the public entry point of the ingest layer.
//
// ReadFile(path, options) reads one rheometer export into a Dataset (see dataset.h) in SI units,
// or throws twistfit::InputError whose what() reads
//   FILE:LINE:COL: what was expected, what was found [dialect: FORMAT, ENCODING, delimiter D, decimal C]
// (LINE is the 1-based physical line, COL the 1-based field index). A UsageError is thrown for
// a bad option value (an unknown --format, an ambiguous --torque-column).
//
// Formats (../shared/docs/formats.md), auto-detected unless ReadOptions::format is set:
//   trios-text, trios-csv, trios-lims, rheocompass, rspace, rheowin, csv.
// Encodings: UTF-8 (with or without BOM), UTF-16LE/BE (BOM, or NULs in every other byte),
// cp1252/Latin-1 when the first 64 KiB are not valid UTF-8. Line ends \n, \r\n and lone \r.
//
// Columns are mapped to quantities by name (English, French, German spellings; TRIOS "(cmd)"
// set-point columns rank below measured ones, "(step)" variants below plain names) and their
// unit is looked up in twistfit/common/units.h. The selected column of a quantity must have a
// known unit: an unknown or missing unit is an InputError naming the column and the accepted
// units, never a silent scale of 1. Time: a step-local clock (Step time, Interval Time,
// Time (action), t_seg) is preferred over the global one (Time, Run time, Time (sequence)).
//
// Missing angular velocity: when a step has angle and time but no velocity channel, the velocity
// is the least-squares slope of angle against time over a centred window of 5 points (2 each side,
// one-sided at the ends of the step; first-order Savitzky-Golay, valid for uneven time steps),
// NaN where fewer than 2 finite points with distinct times are in the window.
// Step::angular_velocity_derived is set and a warning names the columns and the method.
//
// Memory: UTF-8 and cp1252 files are read line by line through a 256 KiB window (LineSource::
// set_file; the mapping serves the format sniffers); channel vectors are
// kept only for the steps ReadOptions::step selects (all steps when it is empty; with
// `metadata_only` none), so memory follows the selected step, not the file; with
// ReadOptions::sink they are handed over in chunks and memory stays flat. UTF-16 files are
// transcoded in memory once (RheoCompass exports are small).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "twistfit/io/dataset.h"

namespace twistfit::io {

// Streaming (ReadOptions::sink): the rows of a kept step in order, a chunk at a time. `step` has
// the index, name, columns and angular_velocity_derived of the step (its channel vectors are
// empty); each pointer is null when the step lacks the channel, else `rows` SI values (NaN for
// a missing cell), exactly the values the Dataset would have held. Valid during the call only.
struct RowChunk {
  const Step& step;
  std::size_t first_row;  // 0-based within the step
  std::size_t rows;
  const double* time_s;
  const double* angle_rad;
  const double* angular_velocity_rad_s;
  const double* torque_Nm;
  const double* normal_force_N;
};

class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void Rows(const RowChunk& chunk) = 0;
};

struct ReadOptions {
  std::string format;        // "" = auto, else one of the format names above
  std::string step;          // "" = all; a 1-based number or an exact step name
  bool metadata_only = false;// count rows and map columns, keep no channel data (inspect)
  // Column overrides: a column name (case-insensitive, exact) or "#K" (1-based field index).
  std::string torque_column, angle_column, velocity_column, normal_force_column, time_column;
  // "NAME=UNIT": the unit of column NAME (replaces or supplies the file's unit).
  std::vector<std::string> column_units;
  // Plain CSV only.
  char delimiter = 0;        // 0 = sniff; ',', ';', '\t', '|'
  char decimal = 0;          // 0 = sniff; '.' or ','
  int skip_lines = -1;       // -1 = find the header; else lines before the header row
  bool no_header = false;    // columns are named column1..columnN (then give units with column_units)
  bool skip_bad_rows = false;// ragged rows are skipped with a warning instead of an error
  // Streaming: the rows of the steps `step` selects go to the sink in chunks of a few thousand
  // as they are read, and are not kept (Step::streamed instead of has_data), so memory does not
  // grow with the file. Warnings and errors are the same as without it; an error may come after
  // rows of the file were handed over (the caller discards what it made of them).
  RowSink* sink = nullptr;
};

// The format names accepted by ReadOptions::format, comma-separated (for help and errors).
std::string_view FormatNames();

// Reads `path`: a regular file, or a stream read whole into memory first ("-" for standard
// input, a pipe such as /dev/stdin or <(...), a FIFO). Messages and Dataset::path name standard
// input kStandardInputName. A directory or a block device is an InputError. Throws InputError
// (unreadable file, bad input) or UsageError (bad options).
inline constexpr std::string_view kStandardInputName = "(standard input)";
Dataset ReadFile(const std::string& path, const ReadOptions& options = {});

// Reads bytes already in memory; `display_path` is used in messages and Dataset::path.
Dataset ReadBuffer(std::string_view bytes, const std::string& display_path,
                   const ReadOptions& options = {});

// "N.m"-style SI unit and the quantity's name as printed by inspect ("torque", "angle", ...).
std::string_view QuantityName(Quantity q);

// The step that `selector` (number or exact name) designates, or nullptr.
const Step* FindStep(const Dataset& ds, std::string_view selector);

}  // namespace twistfit::io
