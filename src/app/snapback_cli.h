// --snapback admm|sdp, on every command that runs edits (troupe crowd edit,
// troupe edit, troupe crowd bench): how a drag's release brings the cage's
// edges back within [0.5, 2] of their rest length (eq. 4.8).
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "base/error.h"
#include "crowd/snapback.h"

namespace troupe::app {

inline constexpr const char* kSnapbackHelp =
    "How a drag's release brings cage edges stretched or squeezed outside [0.5, 2] of their rest length back "
    "within bounds (snapback, eq. 4.8): admm solves the QCQP directly by ADMM and a feasibility pass "
    "(milliseconds); sdp solves the thesis's SDP relaxation with CSDP, rounds it through the same feasibility "
    "pass and reports the relaxation's lower bound on the optimum (0.2 s on a 40-vertex cage, seconds with "
    "interior vertices)";

// Adds --snapback to `cmd`; a value other than admm or sdp is refused
// while parsing: "--snapback: expected admm or sdp, got foo".
inline CLI::Option* add_snapback_option(CLI::App& cmd, crowd::SnapbackAlgorithm& algorithm,
                                        const std::string& help = kSnapbackHelp) {
  return cmd
      .add_option_function<std::string>(
          "--snapback", [&algorithm](const std::string& v) { algorithm = crowd::parse_snapback_algorithm(v); }, help)
      ->default_str(crowd::snapback_algorithm_name(algorithm))
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            try {
              crowd::parse_snapback_algorithm(v);
            } catch (const base::Error&) {
              return "expected admm or sdp, got '" + v + "'";
            }
            return {};
          },
          "admm|sdp"));
}

}  // namespace troupe::app
