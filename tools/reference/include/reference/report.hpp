#pragma once
// Text, JSON and CSV forms of solver results (uav-ref solve / table).
#include <string>
#include <vector>

#include "export/json_writer.hpp"
#include "reference/solver.hpp"

namespace uavref {

// Relative gap (cost - bound) / bound; NaN without a route or a positive bound.
[[nodiscard]] double relative_gap(const SolveResult& r);

// One result as a JSON object (keys in a fixed order; waypoints in shortest
// round-trip form so that a re-check reproduces the verdict exactly).
void write_result(uavexport::JsonWriter& w, const Problem& pb, const SolveResult& r, Effort effort);

// Human-readable summary (several lines).
[[nodiscard]] std::string result_text(const Problem& pb, const SolveResult& r, Effort effort);

// CSV header and one row.
[[nodiscard]] std::string csv_header();
[[nodiscard]] std::string csv_row(const Problem& pb, const SolveResult& r);

}  // namespace uavref
