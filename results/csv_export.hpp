#pragma once
// `adea export`: every table of a results database to OUT/<table>.csv, a header row of column
// names first. Integers as integers, REALs in the shortest form that reads back to the same
// double, text quoted (RFC 4180) when it holds a comma, a quote or a line break, NULL as empty.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace adea::results {

struct ExportedTable {
  std::string table, file;
  std::uint64_t rows = 0; // data rows, the header not counted
};

// Opens `db_path` read-only. Throws std::runtime_error naming the file and the cause.
std::vector<ExportedTable> export_csv(const std::string& db_path, const std::string& out_dir);

} // namespace adea::results
