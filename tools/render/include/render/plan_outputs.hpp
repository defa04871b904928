#pragma once
// The one hook `uav-plan plan` calls to write its pictures and route
// exports (--svg, --png, --show-roadmap, --qgc, --geojson). Usage in
// cmd_plan.cpp:
//
//   auto values = std::set<std::string>{...own options...};
//   auto flags = std::set<std::string>{...};
//   render::add_plan_output_options(values, flags);
//   uavcli::Args args(argc, argv, values, flags);
//   const render::PlanOutputOptions out = render::plan_output_options_from_args(args);
//   render::add_plan_output_files(files, out);  files.check();   // before any work
//   render::check_plan_output_inputs(out, scenario.origin.has_value());
//   ... plan ...
//   render::PlanOutputs po;  // fill po.scene (world, start, goal, route, r_min, roadmap) and po.origin
//   const render::PlanOutputsResult written = render::write_plan_outputs(po, out, files);
//   ... files.finish(...) keeps the pictures of a failed plan, never its exports
//
// --help text for these options: render::plan_output_help().
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "export/geodetic.hpp"
#include "export/json_writer.hpp"
#include "export/route_export.hpp"
#include "render/plan_picture.hpp"
#include "render/png.hpp"

namespace uavcli {
class Args;
class OutputFiles;
}

namespace render {

struct PlanOutputOptions {
  std::optional<std::string> svg_path;
  std::optional<std::string> png_path;
  std::optional<std::string> qgc_path;
  std::optional<std::string> geojson_path;
  bool show_roadmap = false;
  PlanPictureOptions picture;
  uavexport::QgcOptions qgc;
  PngOptions png;

  [[nodiscard]] bool any() const { return svg_path || png_path || qgc_path || geojson_path; }
};

struct PlanOutputs {
  PlanScene scene;                                  // route empty = no route found
  std::optional<uavexport::GeodeticOrigin> origin;  // scenario [mission] origin_*; needed by --qgc/--geojson
  std::string route_name = "route";
};

struct WrittenFile {
  std::string kind;  // "svg", "png", "qgc", "geojson"
  std::string path;
};

struct PlanOutputsResult {
  std::vector<WrittenFile> written;
  // Outputs not written because there is no route (pictures are still drawn).
  std::vector<WrittenFile> skipped_no_route;
};

// Adds "svg", "png", "qgc", "geojson" (values) and "show-roadmap" (flag).
void add_plan_output_options(std::set<std::string>& value_options, std::set<std::string>& flag_options);
// Reads them back. Throws uavcli::UsageError for an empty file name, the same
// file given twice, --show-roadmap without --svg/--png, or a --png name that
// does not end in .png (and --svg not in .svg), so typos do not overwrite
// the wrong file.
[[nodiscard]] PlanOutputOptions plan_output_options_from_args(const uavcli::Args& args);
// Option lines for the command's --help (each ends with '\n').
[[nodiscard]] const char* plan_output_help();

// Declares the requested files: the pictures are reports (kept when the plan
// ran but failed: they show the failure), the route exports are results
// (kept only when the plan succeeded, so a failed plan never leaves a route a
// script could upload).
void add_plan_output_files(uavcli::OutputFiles& files, const PlanOutputOptions& options);
// Bad input found before planning: --qgc/--geojson need the scenario's
// geodetic origin. Throws std::invalid_argument with the fix.
void check_plan_output_inputs(const PlanOutputOptions& options, bool scenario_has_origin);
// Writes every requested output through `files` (to their temporary files;
// files.finish() puts them in place). Throws std::runtime_error /
// std::invalid_argument with a clear message: unwritable file, rsvg-convert
// missing, no origin. When the route is empty the exports are listed in
// skipped_no_route (the command itself reports the planning failure).
PlanOutputsResult write_plan_outputs(const PlanOutputs& outputs, const PlanOutputOptions& options,
                                     uavcli::OutputFiles& files);

// Adds "outputs": {"svg": "...", "png": "...", ..., "skipped_no_route": [...]} to the
// JSON object being written (the command's summary).
void write_outputs_json(uavexport::JsonWriter& w, const PlanOutputsResult& result);

}  // namespace render
