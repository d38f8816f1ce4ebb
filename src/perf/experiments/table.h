// The typed table an experiment measures: named columns with a unit and a
// number format, one row per variant (a label and one cell per column). The
// CSV, the JSON rows, the terminal table and the charts are all made from it;
// nothing reads a written CSV back.
//
// Cells hold the measured values unrounded; a column's format rounds them
// only when written (CSV, JSON and terminal show the same digits).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace troupe::perf::experiments {

enum class Format {
  fixed,    // a real with `decimals` digits after the point ("%.4f")
  general,  // a real, shortest ("%g": 1, 0.5)
  integer,  // a whole number
  text,     // a string
};

struct Column {
  std::string name;  // CSV header field and JSON key, e.g. "mjae_deg"
  std::string unit;  // "°", "cm", "cm/s", "cm/s³", "ms", "s", "frames" or "" (a ratio, a count, a name)
  Format format = Format::fixed;
  int decimals = 4;      // Format::fixed
  bool summary = false;  // shown in the terminal table
};

// An empty cell (monostate: "" in the CSV, null in the JSON), a real, a whole number or a string.
using Cell = std::variant<std::monostate, double, long long, std::string>;

struct Row {
  std::string label;
  std::vector<Cell> cells;  // one per column
};

struct Table {
  std::string file;                    // the CSV's file name in the output folder, e.g. "bases.csv"
  std::string label_column = "label";  // the first header field
  std::vector<Column> columns;
  std::vector<Row> rows;

  // Appends a row; throws base::Error when it has not one cell per column or
  // a real is not finite (no NaN in outputs), naming the file, row and column.
  void add(Row row);

  // The index of a column; throws base::Error when there is none of that name.
  std::size_t column(std::string_view name) const;
  bool has_column(std::string_view name) const;

  // The cell of row r in a column as a real (a real or a whole number; 0 when
  // empty), and as the CSV shows it.
  double real(std::size_t r, std::string_view name) const;
  double real(const Row& row, std::string_view name) const;
  std::string field(std::size_t r, std::string_view name) const;
  std::string field(const Row& row, std::string_view name) const;
  // The real as the CSV rounds it (the value a reader of the CSV sees).
  double rounded(const Row& row, std::string_view name) const;

  // The row of that label, or nullptr.
  const Row* find(std::string_view label) const;
};

// A cell as the CSV writes it in that column.
std::string format_cell(const Column& c, const Cell& v);

// The CSV text: the header (label_column, then the column names), one line per row.
std::string to_csv(const Table& t);

// The rows as JSON objects keyed by "label" and the column names: a number
// as its CSV digits (whole when they are), an empty cell null, text a string.
nlohmann::json to_json_rows(const Table& t);

// The table for a terminal: the label and the summary columns, aligned.
std::string to_terminal(const Table& t);

}  // namespace troupe::perf::experiments
