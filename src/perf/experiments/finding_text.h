// Pieces of the findings' sentences: numbers with units, rankings and the
// protocol, from an experiment's typed table (by its metric columns).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "perf/experiments/context.h"
#include "perf/experiments/spec.h"
#include "perf/experiments/table.h"

namespace troupe::perf::experiments {

std::string deg(double v);   // "6.66°"
std::string cm(double v);    // "1.68 cm"
std::string ordinal(int n);  // "1st", "2nd", "11th"

// Indices of the rows of lowest and highest joint angle error (mjae_deg; the first of ties).
std::size_t best_row(const Table& t);
std::size_t worst_row(const Table& t);
// 1-based rank of a row by joint angle error (1: lowest).
int rank_of(const Table& t, const Row& row);
// The row of lowest joint angle error but `row`.
const Row* best_other(const Table& t, const Row& row);

// "a 6.66°, b 7.04°, ..." sorted by joint angle error; "a 1.68 cm, ..." by joint position error.
std::string ranking(const Table& t);
std::string position_ranking(const Table& t);

// How the evaluation was done: "3 held-out clips, 332 test frames (at most 150 per clip)".
std::string protocol(const Outcome& o, const Context& ctx);

// " (--quick: ...; not the experiment's result)" with --quick, else "".
std::string quick_note(const Context& ctx);

}  // namespace troupe::perf::experiments
