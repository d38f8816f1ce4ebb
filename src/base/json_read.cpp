#include "base/json_read.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/text.h"

namespace troupe::base {

using json = nlohmann::json;

namespace {

// ---------------------------------------------------------------- locating

// Line of the value at a JSON location ("characters[3].path[12]") in text
// that parsed; 0 when the location is empty or not found.
std::size_t skip_ws(std::string_view t, std::size_t p) {
  while (p < t.size() && (t[p] == ' ' || t[p] == '\t' || t[p] == '\n' || t[p] == '\r')) ++p;
  return p;
}

std::size_t skip_string(std::string_view t, std::size_t p) {  // p at the opening quote
  ++p;
  while (p < t.size()) {
    if (t[p] == '\\')
      p += 2;
    else if (t[p] == '"')
      return p + 1;
    else
      ++p;
  }
  return t.size();
}

std::size_t skip_value(std::string_view t, std::size_t p) {
  if (p >= t.size()) return t.size();
  if (t[p] == '"') return skip_string(t, p);
  if (t[p] == '{' || t[p] == '[') {
    long depth = 0;
    while (p < t.size()) {
      const char c = t[p];
      if (c == '"') {
        p = skip_string(t, p);
        continue;
      }
      if (c == '{' || c == '[') ++depth;
      if ((c == '}' || c == ']') && --depth == 0) return p + 1;
      ++p;
    }
    return t.size();
  }
  while (p < t.size() && std::strchr(",]} \t\r\n", t[p]) == nullptr) ++p;
  return p;
}

long line_of_impl(std::string_view t, std::string_view where) {
  if (where.empty()) return 0;
  std::size_t p = skip_ws(t, 0);
  std::size_t w = 0;
  while (w < where.size()) {
    if (where[w] == '.') ++w;
    if (w < where.size() && where[w] == '[') {
      const std::size_t close = where.find(']', w);
      if (close == std::string_view::npos) return 0;
      std::size_t n = 0;
      if (std::from_chars(where.data() + w + 1, where.data() + close, n).ec != std::errc()) return 0;
      if (p >= t.size() || t[p] != '[') return 0;
      p = skip_ws(t, p + 1);
      for (std::size_t k = 0; k < n; ++k) {
        if (p >= t.size() || t[p] == ']') return 0;
        p = skip_ws(t, skip_value(t, p));
        if (p >= t.size() || t[p] != ',') return 0;
        p = skip_ws(t, p + 1);
      }
      if (p >= t.size() || t[p] == ']') return 0;
      w = close + 1;
    } else {
      std::size_t end = where.find_first_of(".[", w);
      if (end == std::string_view::npos) end = where.size();
      const std::string_view key = where.substr(w, end - w);
      if (p >= t.size() || t[p] != '{') return 0;
      p = skip_ws(t, p + 1);
      for (;;) {
        if (p >= t.size() || t[p] != '"') return 0;
        const std::size_t key_end = skip_string(t, p);
        if (key_end >= t.size() || key_end < p + 2) return 0;
        const std::string_view raw = t.substr(p + 1, key_end - p - 2);
        p = skip_ws(t, key_end);
        if (p >= t.size() || t[p] != ':') return 0;
        p = skip_ws(t, p + 1);
        if (raw == key) break;
        p = skip_ws(t, skip_value(t, p));
        if (p >= t.size() || t[p] != ',') return 0;
        p = skip_ws(t, p + 1);
      }
      w = end;
    }
  }
  return 1 + static_cast<long>(std::count(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(p), '\n'));
}

// ---------------------------------------------------------------- parsing

// Builds the DOM like nlohmann's own parser, but refuses duplicate keys and
// keeps where a syntax error happened (byte offset and JSON location).
class DomBuilder final : public nlohmann::json_sax<json> {
 public:
  explicit DomBuilder(json& root) : root_(root) {}

  bool null() override { return value(nullptr); }
  bool boolean(bool v) override { return value(v); }
  bool number_integer(number_integer_t v) override { return value(v); }
  bool number_unsigned(number_unsigned_t v) override { return value(v); }
  bool number_float(number_float_t v, const string_t& /*text*/) override { return value(v); }
  bool string(string_t& v) override { return value(std::move(v)); }
  bool binary(binary_t& /*v*/) override { return false; }  // never in JSON text
  bool start_object(std::size_t /*elements*/) override { return open(json::object()); }
  bool key(string_t& k) override {
    json& obj = *stack_.back();
    if (obj.contains(k)) {
      error_where_ = location(false);
      error_ = "duplicate key \"" + base::escape_control(k) + "\"";
      return false;
    }
    pending_ = &obj[k];
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t /*elements*/) override { return open(json::array()); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t position, const std::string& /*last_token*/, const json::exception& ex) override {
    error_position_ = position;
    std::string what = ex.what();
    if (const std::size_t b = what.find("] "); b != std::string::npos) what.erase(0, b + 2);
    if (what.rfind("parse error", 0) == 0)
      if (const std::size_t c = what.find(": "); c != std::string::npos) what.erase(0, c + 2);
    if (ex.id == 406) {  // number overflow: a literal like 1e999
      error_where_ = location(true);
      error_ = what + " (expected a finite number)";
    } else {
      error_ = "invalid JSON: " + what;
    }
    return false;
  }

  const std::string& error() const { return error_; }
  const std::string& error_where() const { return error_where_; }
  std::size_t error_position() const { return error_position_; }  // bytes read up to the error; 0 if none

 private:
  json* place(json&& v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    json& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(std::move(v));
      return &top.back();
    }
    *pending_ = std::move(v);
    return pending_;
  }
  bool value(json&& v) {
    place(std::move(v));
    return true;
  }
  bool open(json&& container) {
    if (stack_.size() >= kMaxJsonDepth) {
      error_ = "arrays and objects nested deeper than " + std::to_string(kMaxJsonDepth) + " levels";
      return false;
    }
    stack_.push_back(place(std::move(container)));
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  // The JSON location of the innermost open container (plus, with `next`,
  // of the value about to be added to it), for messages only.
  std::string location(bool next) const {
    std::string where;
    const auto step = [&](const json& parent, const json* child) {
      if (parent.is_array()) {
        where += "[" + std::to_string(child == nullptr ? parent.size() : parent.size() - 1) + "]";
        return;
      }
      for (const auto& [k, v] : parent.items())
        if (&v == child) {
          if (!where.empty()) where += '.';
          where += k;
          return;
        }
    };
    for (std::size_t l = 1; l < stack_.size(); ++l) step(*stack_[l - 1], stack_[l]);
    if (next && !stack_.empty()) step(*stack_.back(), stack_.back()->is_array() ? nullptr : pending_);
    return where;
  }

  json& root_;
  std::vector<json*> stack_;
  json* pending_ = nullptr;
  std::string error_, error_where_;
  std::size_t error_position_ = 0;
};

// The 1-based line where `t` first nests deeper than kMaxJsonDepth arrays
// and objects, 0 when it never does (strings skipped, syntax not checked).
long too_deep_line(std::string_view t) {
  std::size_t depth = 0;
  long line = 1;
  for (std::size_t p = 0; p < t.size(); ++p) {
    const char c = t[p];
    if (c == '\n') {
      ++line;
    } else if (c == '"') {
      for (++p; p < t.size() && t[p] != '"'; ++p) {
        if (t[p] == '\\')
          ++p;
        else if (t[p] == '\n')
          ++line;
      }
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxJsonDepth) return line;
    } else if ((c == '}' || c == ']') && depth > 0) {
      --depth;
    }
  }
  return 0;
}

}  // namespace

long json_line_of(std::string_view text, std::string_view where) { return line_of_impl(text, where); }

json parse_json_strict(std::string_view text, const std::string& name) {
  if (const long line = too_deep_line(text); line > 0)
    throw base::ParseError(name, line,
                           "arrays and objects nested deeper than " + std::to_string(kMaxJsonDepth) +
                               " levels (expected at most " + std::to_string(kMaxJsonDepth) + ")");
  json doc;
  DomBuilder sax(doc);
  if (!json::sax_parse(text, &sax)) {
    long line = 0;
    if (sax.error_position() > 0) {
      std::size_t end = std::min(sax.error_position() - 1, text.size());
      if (end == text.size() && end > 0 && text[end - 1] == '\n') --end;  // end of input: its last line
      line = 1 + static_cast<long>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
    } else {
      line = line_of_impl(text, sax.error_where());
    }
    const std::string& w = sax.error_where();
    throw base::ParseError(name, line, w.empty() ? sax.error() : w + ": " + sax.error());
  }
  return doc;
}

std::string json_exception_text(const nlohmann::json::exception& e) {
  std::string_view s = e.what();
  if (s.substr(0, 16) == "[json.exception.") {
    const auto end = s.find("] ");
    if (end != std::string_view::npos) s.remove_prefix(end + 2);
  }
  return std::string(s);
}

}  // namespace troupe::base
