// The options by which the `troupe crowd` commands that give characters
// their locomotion clips (import, clips, export) choose them
// (crowd/clip_variety.h), and the summary they print of the result.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "crowd/clip_variety.h"
#include "crowd/locomotion.h"

namespace CLI {
class App;
}

namespace troupe::app {

struct ClipCliOptions {
  std::string library = "all";                        // all | classic
  std::string match = "varied";                       // varied | nearest
  std::string styles;                                 // --style S,S
  std::vector<std::string> style_ids, style_regions;  // IDS:STYLES, POINTS:STYLES
  crowd::ClipChoiceOptions choice;
};

// --library, --match, --style, --style-ids, --style-region, --seed,
// --speed-tolerance, --turn-tolerance, --neighbour-distance.
void add_clip_options(CLI::App& cmd, ClipCliOptions& o);

// Whether any style option was given.
bool styles_given(const ClipCliOptions& o);

// The library options and the choice options the command line asks for.
// Throws base::Error (naming the option and `command`) for a bad value.
crowd::LocomotionOptions library_options(const ClipCliOptions& o, const std::string& command);
crowd::ClipChoiceOptions choice_options(const ClipCliOptions& o, const std::string& command);

// What was chosen, for the summaries: the spread of the clips over the
// characters counted, the choice's report (when a choice was made) and the
// library's size and load time (when it was loaded).
struct ClipOutcome {
  crowd::ClipSummary summary;
  bool chosen = false;
  crowd::ClipChoiceReport report;
  const crowd::LocomotionLibrary* library = nullptr;
};

// Two or three lines: "clips: 43 distinct for 428 characters; gaits walk 420, run 8; styles ...",
// the neighbours and the speed match, the library.
std::string clip_summary_text(const ClipOutcome& o);
// The same as one JSON object: distinct, characters, with_clip, per_gait,
// per_style, per_clip, and (chosen) assigned, outside_tolerance,
// neighbour_pairs, same_clip_pairs, same_phase_pairs, tied_pairs,
// tied_same_clip_pairs, max_speed_off,
// mean_speed_off, max_turn_off_deg_s, and (library) library_clips,
// library_skipped, library_load_s.
nlohmann::json clip_summary_json(const ClipOutcome& o);

}  // namespace troupe::app
