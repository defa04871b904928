#include "render/plan_outputs.hpp"

#include <cmath>
#include <stdexcept>

#include "uavcli/args.hpp"
#include "uavcli/outputs.hpp"

namespace render {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::optional<std::string> file_option(const uavcli::Args& args, const std::string& name) {
  std::optional<std::string> v = args.value(name);
  if (v && v->empty()) {
    throw uavcli::UsageError(std::string("--") + name + " needs a file name");
  }
  return v;
}

}  // namespace

void add_plan_output_options(std::set<std::string>& value_options, std::set<std::string>& flag_options) {
  value_options.insert({"svg", "png", "qgc", "geojson"});
  flag_options.insert("show-roadmap");
}

PlanOutputOptions plan_output_options_from_args(const uavcli::Args& args) {
  PlanOutputOptions o;
  o.svg_path = file_option(args, "svg");
  o.png_path = file_option(args, "png");
  o.qgc_path = file_option(args, "qgc");
  o.geojson_path = file_option(args, "geojson");
  o.show_roadmap = args.flag("show-roadmap");
  o.picture.show_roadmap = o.show_roadmap;
  if (o.svg_path && !ends_with(*o.svg_path, ".svg")) {
    throw uavcli::UsageError(std::string("--svg: '") + *o.svg_path + "' should end in .svg");
  }
  if (o.png_path && !ends_with(*o.png_path, ".png")) {
    throw uavcli::UsageError(std::string("--png: '") + *o.png_path + "' should end in .png");
  }
  if (o.show_roadmap && !o.svg_path && !o.png_path) {
    throw uavcli::UsageError("--show-roadmap needs --svg or --png");
  }
  const std::vector<std::pair<const char*, const std::optional<std::string>*>> all = {
      {"svg", &o.svg_path}, {"png", &o.png_path}, {"qgc", &o.qgc_path}, {"geojson", &o.geojson_path}};
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      if (*all[i].second && *all[j].second && **all[i].second == **all[j].second) {
        throw uavcli::UsageError(std::string("--") + all[i].first + " and --" + all[j].first + " name the same file '" +
                                 **all[i].second + "'");
      }
    }
  }
  return o;
}

const char* plan_output_help() {
  return "  --svg FILE          write the plan picture (top view with terrain contours, route, turn arcs,\n"
         "                      no-fly zones; altitude profile with terrain and clearance line)\n"
         "  --png FILE          the same picture as PNG (needs rsvg-convert, Debian package librsvg2-bin)\n"
         "  --show-roadmap      overlay the planner's roadmap (nodes and edges) on the picture\n"
         "  --qgc FILE          write the route as a QGroundControl waypoint file (QGC WPL 110,\n"
         "                      MAV_FRAME_GLOBAL: altitudes above mean sea level); needs\n"
         "                      [mission] origin_lat_deg, origin_lon_deg, origin_alt_m in the scenario\n"
         "  --geojson FILE      write the route as GeoJSON (LineString + waypoint Points; same origin)\n";
}

void add_plan_output_files(uavcli::OutputFiles& files, const PlanOutputOptions& options) {
  using uavcli::Keep;
  files.add_if_set("svg", options.svg_path, Keep::kWhenRan);
  files.add_if_set("png", options.png_path, Keep::kWhenRan);
  files.add_if_set("qgc", options.qgc_path, Keep::kOnSuccess);
  files.add_if_set("geojson", options.geojson_path, Keep::kOnSuccess);
}

void check_plan_output_inputs(const PlanOutputOptions& options, bool scenario_has_origin) {
  if ((options.qgc_path || options.geojson_path) && !scenario_has_origin) {
    throw std::invalid_argument(
        "--qgc/--geojson need the scenario's geodetic origin: add origin_lat_deg, origin_lon_deg and origin_alt_m "
        "to its [mission] table");
  }
}

PlanOutputsResult write_plan_outputs(const PlanOutputs& outputs, const PlanOutputOptions& options,
                                     uavcli::OutputFiles& files) {
  PlanOutputsResult result;
  check_plan_output_inputs(options, outputs.origin.has_value());
  if (options.svg_path || options.png_path) {
    PlanPictureOptions pic = options.picture;
    pic.show_roadmap = options.show_roadmap;
    const std::string svg = render_plan_svg(outputs.scene, pic);
    if (options.svg_path) {
      files.write(*options.svg_path, svg);
      result.written.push_back({"svg", *options.svg_path});
    }
    if (options.png_path) {
      if (options.svg_path) {
        svg_file_to_png(files.temp_path(*options.svg_path), files.temp_path(*options.png_path), options.png);
      } else {
        svg_text_to_png(svg, files.temp_path(*options.png_path), options.png);
      }
      result.written.push_back({"png", *options.png_path});
    }
  }
  if (!options.qgc_path && !options.geojson_path) {
    return result;
  }
  if (outputs.scene.route.size() < 2) {
    if (options.qgc_path) {
      result.skipped_no_route.push_back({"qgc", *options.qgc_path});
    }
    if (options.geojson_path) {
      result.skipped_no_route.push_back({"geojson", *options.geojson_path});
    }
    return result;
  }
  uavexport::ScenarioGeoreference geo;
  const uavexport::GeoStatus st = uavexport::ScenarioGeoreference::make(*outputs.origin, geo);
  if (st != uavexport::GeoStatus::kOk) {
    throw std::invalid_argument(std::string("scenario origin: ") + uavexport::to_string(st));
  }
  if (options.qgc_path) {
    files.write(*options.qgc_path, uavexport::qgc_wpl_text(outputs.scene.route, geo, options.qgc));
    result.written.push_back({"qgc", *options.qgc_path});
  }
  if (options.geojson_path) {
    uavexport::GeoJsonOptions gj;
    gj.route_name = outputs.route_name;
    if (std::isfinite(outputs.scene.turn_radius_m)) {
      gj.turn_radius_m = outputs.scene.turn_radius_m;
    }
    files.write(*options.geojson_path, uavexport::geojson_text(outputs.scene.route, geo, gj));
    result.written.push_back({"geojson", *options.geojson_path});
  }
  return result;
}

void write_outputs_json(uavexport::JsonWriter& w, const PlanOutputsResult& result) {
  w.key("outputs").begin_object();
  for (const WrittenFile& f : result.written) {
    w.key(f.kind).string(f.path);
  }
  if (!result.skipped_no_route.empty()) {
    w.key("skipped_no_route").begin_array();
    for (const WrittenFile& f : result.skipped_no_route) {
      w.string(f.kind);
    }
    w.end_array();
  }
  w.end_object();
}

}  // namespace render
