#include "perf/experiments/table.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "base/error.h"
#include "base/text.h"

namespace troupe::perf::experiments {

namespace {

bool is_whole(const std::string& f) {
  const std::size_t first = !f.empty() && f[0] == '-' ? 1 : 0;
  return f.size() > first && f.size() < 16 &&
         std::all_of(f.begin() + static_cast<long>(first), f.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
}

}  // namespace

void Table::add(Row row) {
  if (row.cells.size() != columns.size())
    throw base::Error(file + ": row '" + row.label + "' has " + std::to_string(row.cells.size()) +
                      " fields, the header " + std::to_string(columns.size()));
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (const double* v = std::get_if<double>(&row.cells[c]); v && !std::isfinite(*v))
      throw base::Error(file + ", row '" + row.label + "': " + columns[c].name + " is not a finite number (" +
                        std::to_string(*v) + ")");
  rows.push_back(std::move(row));
}

std::size_t Table::column(std::string_view name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c].name == name) return c;
  throw base::Error(file + ": no column '" + std::string(name) + "'");
}

bool Table::has_column(std::string_view name) const {
  return std::any_of(columns.begin(), columns.end(), [&](const Column& c) { return c.name == name; });
}

double Table::real(const Row& row, std::string_view name) const {
  const Cell& v = row.cells[column(name)];
  if (const double* d = std::get_if<double>(&v)) return *d;
  if (const long long* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
  return 0;
}

double Table::real(std::size_t r, std::string_view name) const { return real(rows[r], name); }

std::string Table::field(const Row& row, std::string_view name) const {
  const std::size_t c = column(name);
  return format_cell(columns[c], row.cells[c]);
}

std::string Table::field(std::size_t r, std::string_view name) const { return field(rows[r], name); }

double Table::rounded(const Row& row, std::string_view name) const {
  return std::strtod(field(row, name).c_str(), nullptr);
}

const Row* Table::find(std::string_view label) const {
  for (const Row& r : rows)
    if (r.label == label) return &r;
  return nullptr;
}

std::string format_cell(const Column& c, const Cell& v) {
  if (std::holds_alternative<std::monostate>(v)) return "";
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  if (const long long* i = std::get_if<long long>(&v)) return std::to_string(*i);
  const double d = std::get<double>(v);
  if (c.format == Format::general) return fmt::format("{:g}", d);
  if (c.format == Format::integer) return std::to_string(std::llround(d));
  return fmt::format("{:.{}f}", d, c.decimals);
}

std::string to_csv(const Table& t) {
  std::string s = t.label_column;
  for (const auto& c : t.columns) s += "," + base::csv_field(c.name);
  s += "\n";
  for (const Row& r : t.rows) {
    s += base::csv_field(r.label);
    for (std::size_t c = 0; c < t.columns.size(); ++c)
      s += "," + base::csv_field(format_cell(t.columns[c], r.cells[c]));
    s += "\n";
  }
  return s;
}

nlohmann::json to_json_rows(const Table& t) {
  nlohmann::json rows = nlohmann::json::array();
  for (const Row& r : t.rows) {
    nlohmann::json row = nlohmann::json::object();
    row["label"] = r.label;
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      const Cell& v = r.cells[c];
      const std::string& key = t.columns[c].name;
      if (std::holds_alternative<std::monostate>(v)) {
        row[key] = nullptr;
      } else if (const std::string* s = std::get_if<std::string>(&v)) {
        row[key] = *s;
      } else if (const long long* i = std::get_if<long long>(&v)) {
        row[key] = *i;
      } else {
        // The number as its CSV digits: what a reader of the CSV gets.
        const std::string f = format_cell(t.columns[c], v);
        if (is_whole(f))
          row[key] = std::stoll(f);
        else
          row[key] = std::strtod(f.c_str(), nullptr);
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string to_terminal(const Table& t) {
  std::vector<std::size_t> cols;
  for (std::size_t c = 0; c < t.columns.size(); ++c)
    if (t.columns[c].summary) cols.push_back(c);
  std::size_t label_width = std::max<std::size_t>(5, t.label_column.size());
  for (const Row& r : t.rows) label_width = std::max(label_width, r.label.size());
  auto line = [&](const std::string& label, auto&& field) {
    std::string s = fmt::format("{:<{}}", label, label_width);
    for (std::size_t c : cols)
      s += fmt::format(" {:>{}}", field(c), std::max<std::size_t>(t.columns[c].name.size(), 8));
    return s + "\n";
  };
  std::string s = line("label", [&](std::size_t c) { return t.columns[c].name; });
  for (const Row& r : t.rows) s += line(r.label, [&](std::size_t c) { return format_cell(t.columns[c], r.cells[c]); });
  return s;
}

}  // namespace troupe::perf::experiments
