// What the studio's two script formats (`troupe edit --script`, `troupe
// view --script`) share: the list of events is a bare JSON array, or
// {"format": FORMAT, "version": 1, "events": […]} with no other key.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "base/error.h"

namespace troupe::gui {

// The event array of `doc`. `fail(where, what)` reports a problem with
// the JSON location of it ("" : the document, "version", "events", …) and
// must throw.
template <class Fail>
const nlohmann::json& script_event_list(const nlohmann::json& doc, const std::string& format, Fail&& fail) {
  const nlohmann::json* events = &doc;
  if (doc.is_object()) {
    // (json::value() would throw json's own type_error for a format or version of another type.)
    const auto f = doc.find("format");
    if (f == doc.end() || !f->is_string() || f->get_ref<const std::string&>() != format)
      fail("", "expected a list of events or {\"format\": \"" + format + "\", \"version\": 1, \"events\": […]}");
    const auto v = doc.find("version");
    if (v == doc.end() || !v->is_number_integer() || v->get<long long>() != 1) fail("version", "expected version 1");
    for (const auto& [key, value] : doc.items())
      if (key != "format" && key != "version" && key != "events") fail(key, "unknown key \"" + key + "\"");
    if (!doc.contains("events")) fail("", "expected \"events\": […]");
    events = &doc["events"];
  }
  if (!events->is_array()) fail(doc.is_object() ? "events" : "", "expected an array of events");
  return *events;
}

// The error both readers throw: `name:line: where: what` (line 1 when the
// location has no line).
[[noreturn]] inline void throw_script_error(const std::string& name, long line, const std::string& where,
                                            const std::string& what) {
  throw base::ParseError(name, line > 0 ? line : 1, (where.empty() ? "" : where + ": ") + what);
}

// A finite number at `w`, else `fail(w, what)`.
template <class Fail>
double script_number(const nlohmann::json& j, const std::string& w, Fail&& fail) {
  if (!j.is_number()) fail(w, "expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(w, "expected a finite number");
  return v;
}

}  // namespace troupe::gui
