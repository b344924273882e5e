// twistfit/io/dataset.h — what a reader hands to the rest of the tool: tidy SI channels.
//
// Contract (owned by the io layer; fields may be added, not renamed):
// - Every channel vector of a Step is either empty (the channel is absent from the file) or has
//   exactly `rows` entries. A cell that is missing in a row where the step has the channel is NaN
//   (never 0). Values are SI: s, rad, rad/s, N.m, N.
// - `angular_velocity_derived` is true when the file had no velocity channel and it was derived
//   from angle and time (the method is named in `warnings`).
// - Steps are numbered from 1 in file order (../shared/docs/cli.md, inspect).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace twistfit::io {

enum class Quantity { kTorque, kAngle, kAngularVelocity, kNormalForce, kTime, kOther };

struct ColumnInfo {
  std::string name;     // as in the file (transcoded to UTF-8)
  std::string unit;     // as in the file
  Quantity quantity = Quantity::kOther;
  std::string si_unit;  // "N.m", "rad", "rad/s", "N", "s", or "" for other
  double scale = 1.0;   // value_SI = value_file * scale
  bool used = false;    // selected as the step's channel for its quantity
  int field = 0;        // 1-based field index of the column in the file's rows
};

// Smallest and largest finite value read in a used channel (SI); NaN when there is none.
struct ChannelRange {
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};

struct Step {
  int index = 0;        // 1-based, file order
  std::string name;
  std::size_t rows = 0; // valid data points
  std::vector<ColumnInfo> columns;
  std::vector<double> time_s;
  std::vector<double> angle_rad;
  std::vector<double> angular_velocity_rad_s;
  std::vector<double> torque_Nm;
  std::vector<double> normal_force_N;
  bool angular_velocity_derived = false;
  std::uint64_t first_line = 0;  // physical line of the step's header (or first row), 1-based
  bool has_data = false;         // channel vectors were kept (ReadOptions::step/metadata_only)
  bool streamed = false;         // the rows went to ReadOptions::sink instead (vectors empty)
  // Per Quantity (kTorque .. kTime): the range of the used column, filled also with
  // metadata_only (a derived angular velocity has none).
  ChannelRange range[5];
};

struct Dataset {
  std::string path;
  std::string format;    // trios-text, trios-csv, trios-lims, rheocompass, rspace, rheowin, csv
  std::string encoding;  // utf-8, utf-8-bom, utf-16le, utf-16be, cp1252
  std::string delimiter; // "\t", ",", ";", "|"
  std::string decimal;   // "." or ","
  std::vector<Step> steps;
  std::vector<std::string> warnings;
  std::uint64_t preamble_lines = 0;  // plain CSV: lines skipped above the header row
  // Header facts as the export states them, in file order, under these keys: "instrument",
  // "geometry", "date", "sample", "operator", "software", "procedure", "project", "test",
  // "source" (the file name the instrument software recorded). Only what the export has.
  std::vector<std::pair<std::string, std::string>> metadata;
};

}  // namespace twistfit::io
