// The `uav-plan plan` output hook (options, files) and PNG conversion.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/plan_outputs.hpp"
#include "render/png.hpp"
#include "require.hpp"
#include "seed_scenario.hpp"
#include "temp_dir.hpp"
#include "uavcli/args.hpp"
#include "uavcli/outputs.hpp"

namespace {

using Outputs = uavtest::TempDirTest;

uavcli::Args parse(std::vector<std::string> argv) {
  std::set<std::string> values = {"seed"};
  std::set<std::string> flags = {"json"};
  render::add_plan_output_options(values, flags);
  std::vector<char*> raw;
  for (std::string& a : argv) {
    raw.push_back(a.data());
  }
  return uavcli::Args(static_cast<int>(raw.size()), raw.data(), values, flags);
}

bool rsvg_available() {
  return std::system("command -v rsvg-convert >/dev/null 2>&1") == 0;
}

// Width and height from the PNG's IHDR chunk (big-endian at bytes 16..23).
std::pair<std::uint32_t, std::uint32_t> png_size(const std::string& file) {
  std::ifstream f(file, std::ios::binary);
  std::string b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (b.size() < 24 || b.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || b.compare(12, 4, "IHDR") != 0) {
    return {0, 0};
  }
  auto be32 = [&](std::size_t o) {
    return (static_cast<std::uint32_t>(static_cast<unsigned char>(b[o])) << 24) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(b[o + 1])) << 16) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(b[o + 2])) << 8) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(b[o + 3]));
  };
  return {be32(16), be32(20)};
}

TEST_F(Outputs, OptionsAreParsedAndChecked) {
  const auto o = render::plan_output_options_from_args(
      parse({"scenario.toml", "--svg", "a.svg", "--qgc=r.waypoints", "--geojson", "r.geojson", "--show-roadmap"}));
  EXPECT_EQ(*o.svg_path, "a.svg");
  EXPECT_FALSE(o.png_path.has_value());
  EXPECT_EQ(*o.qgc_path, "r.waypoints");
  EXPECT_TRUE(o.show_roadmap);
  EXPECT_TRUE(o.any());
  EXPECT_THROW((void)render::plan_output_options_from_args(parse({"--svg", "a.png"})), uavcli::UsageError);
  EXPECT_THROW((void)render::plan_output_options_from_args(parse({"--png", "a.svg"})), uavcli::UsageError);
  EXPECT_THROW((void)render::plan_output_options_from_args(parse({"--show-roadmap"})), uavcli::UsageError);
  EXPECT_THROW((void)render::plan_output_options_from_args(parse({"--qgc", "x.txt", "--geojson", "x.txt"})),
               uavcli::UsageError);
  EXPECT_THROW((void)render::plan_output_options_from_args(parse({"--qgc="})), uavcli::UsageError);
  EXPECT_FALSE(render::plan_output_options_from_args(parse({"scenario.toml"})).any());
  EXPECT_NE(std::string(render::plan_output_help()).find("--geojson FILE"), std::string::npos);
}

TEST_F(Outputs, WritesEveryRequestedFile) {
  render::PlanOutputs po;
  po.scene = seed::uav1_scene();
  po.origin = uavexport::GeodeticOrigin{47.397742, 8.545594, 488.0, 0.0};
  render::PlanOutputOptions o;
  o.svg_path = path("plan.svg");
  o.qgc_path = path("plan.waypoints");
  o.geojson_path = path("plan.geojson");
  if (rsvg_available()) {
    o.png_path = path("plan.png");
  }
  std::ostringstream err;
  uavcli::OutputFiles files("test", err);
  render::add_plan_output_files(files, o);
  files.check();
  const render::PlanOutputsResult res = render::write_plan_outputs(po, o, files);
  for (const auto& f : res.written) {
    EXPECT_FALSE(std::filesystem::exists(f.path)) << f.kind << ": in place before the run ended";
  }
  files.finish(uavcli::Outcome::kSucceeded);
  EXPECT_EQ(res.written.size(), o.png_path ? 4U : 3U);
  EXPECT_TRUE(res.skipped_no_route.empty());
  for (const auto& f : res.written) {
    EXPECT_GT(std::filesystem::file_size(f.path), 100U) << f.kind;
  }
  std::ifstream q(*o.qgc_path);
  std::string first;
  std::getline(q, first);
  EXPECT_EQ(first, "QGC WPL 110");
  uavexport::JsonWriter w(0);
  w.begin_object();
  render::write_outputs_json(w, res);
  w.end_object();
  EXPECT_NE(w.str().find("\"outputs\": {\"svg\": "), std::string::npos) << w.str();
  EXPECT_NE(w.str().find("\"qgc\": "), std::string::npos);
}

TEST_F(Outputs, ExportsNeedAnOriginAndARoute) {
  render::PlanOutputs po;
  po.scene = seed::uav1_scene();
  render::PlanOutputOptions o;
  o.svg_path = path("p.svg");
  o.qgc_path = path("p.waypoints");
  // Bad input found before any work: no origin for the export.
  try {
    render::check_plan_output_inputs(o, false);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("origin_lat_deg"), std::string::npos) << e.what();
  }
  std::ostringstream err;
  uavcli::OutputFiles files("test", err);
  render::add_plan_output_files(files, o);
  files.check();
  EXPECT_THROW((void)render::write_plan_outputs(po, o, files), std::invalid_argument);
  po.scene.route.clear();
  po.origin = uavexport::GeodeticOrigin{47.0, 8.0, 400.0, 0.0};
  const auto res = render::write_plan_outputs(po, o, files);
  ASSERT_EQ(res.skipped_no_route.size(), 1U);
  EXPECT_EQ(res.skipped_no_route[0].kind, "qgc");
  // The plan failed (exit 1): the picture shows it and is kept, the export is not.
  files.finish(uavcli::Outcome::kRanButFailed);
  EXPECT_TRUE(std::filesystem::exists(*o.svg_path));
  EXPECT_FALSE(std::filesystem::exists(*o.qgc_path));
}

TEST_F(Outputs, PngHasTheSvgSize) {
  if (!rsvg_available()) {
    UAV_SKIP_OR_FAIL("UAV_REQUIRE_TOOLS", "rsvg-convert (librsvg2-bin) not installed");
  }
  const std::string svg =
      "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"120\" height=\"80\" "
      "viewBox=\"0 0 120 80\"><rect x=\"10\" y=\"10\" width=\"50\" height=\"30\" fill=\"#1f4e9c\"/></svg>\n";
  render::svg_text_to_png(svg, path("t.png"));
  EXPECT_EQ(png_size(path("t.png")), (std::pair<std::uint32_t, std::uint32_t>{120, 80}));
  EXPECT_FALSE(std::filesystem::exists(path("t.png") + ".src.svg"));
  render::PngOptions wide;
  wide.width_px = 240;
  render::svg_text_to_png(svg, path("w.png"), wide);
  EXPECT_EQ(png_size(path("w.png")), (std::pair<std::uint32_t, std::uint32_t>{240, 160}));
}

TEST_F(Outputs, PngReportsAMissingToolOrABadSvg) {
  render::PngOptions o;
  o.tool = "/nonexistent/rsvg-convert-missing";
  try {
    render::svg_text_to_png("<svg/>", path("x.png"), o);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("librsvg2-bin"), std::string::npos) << e.what();
  }
  if (rsvg_available()) {
    std::ofstream(path("bad.svg")) << "this is not svg";
    try {
      render::svg_file_to_png(path("bad.svg"), path("bad.png"));
      FAIL() << "expected an exception";
    } catch (const std::runtime_error& e) {
      // The tool's own complaint is part of the message (and not spilled on our stderr).
      EXPECT_NE(std::string(e.what()).find("failed converting '" + path("bad.svg") + "' (exit status "),
                std::string::npos)
          << e.what();
      const std::string bare = "PNG: 'rsvg-convert' failed converting '" + path("bad.svg") + "' (exit status 1)";
      EXPECT_GT(std::string(e.what()).size(), bare.size());
    }
    EXPECT_FALSE(std::filesystem::exists(path("bad.png")));
  }
}

}  // namespace

// ---- uavcli::OutputFiles, the one helper behind every command's outputs

namespace {

const auto& slurp = uavtest::read_file;

std::vector<std::string> listing(const std::filesystem::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    v.push_back(e.path().filename().string());
  }
  std::sort(v.begin(), v.end());
  return v;
}

std::string check_error(uavcli::OutputFiles& f) {
  try {
    f.check();
  } catch (const uavcli::UsageError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_F(Outputs, OutputPathsAreCheckedBeforeAnyWork) {
  std::ostringstream err;
  {
    uavcli::OutputFiles f("t", err);
    f.add("json", path("nodir/x.json"), uavcli::Keep::kWhenRan);
    EXPECT_NE(check_error(f).find("--json: cannot write '" + path("nodir/x.json") + "': directory"), std::string::npos)
        << check_error(f);
  }
  {
    uavcli::OutputFiles f("t", err);
    f.add("svg", dir_.string(), uavcli::Keep::kWhenRan);
    EXPECT_NE(check_error(f).find("is a directory"), std::string::npos);
  }
  {
    std::ofstream(path("in.toml")) << "x = 1\n";
    uavcli::OutputFiles f("t", err);
    f.add_input(path("in.toml"));
    f.add("json", dir_.string() + "/../" + dir_.filename().string() + "/in.toml", uavcli::Keep::kWhenRan);
    EXPECT_NE(check_error(f).find("is an input file"), std::string::npos);
  }
  {
    uavcli::OutputFiles f("t", err);
    f.add("svg", path("a.out"), uavcli::Keep::kWhenRan);
    f.add("png", path("a.out"), uavcli::Keep::kWhenRan);
    EXPECT_NE(check_error(f).find("--png: names the same file as --svg"), std::string::npos) << check_error(f);
  }
  {
    uavcli::OutputFiles f("t", err);
    f.add("json", "-", uavcli::Keep::kWhenRan);
    EXPECT_NE(check_error(f).find("stdout"), std::string::npos);
  }
  {
    uavcli::OutputFiles f("t", err);
    f.add("json", "/dev/null", uavcli::Keep::kWhenRan);  // renaming over a device would replace it
    EXPECT_NE(check_error(f).find("not a regular file"), std::string::npos);
  }
  EXPECT_EQ(listing(dir_), std::vector<std::string>{"in.toml"});  // no temporary files left
}

TEST_F(Outputs, FilesAppearOnlyWhenTheRunEndsAndOnlyWhatTheOutcomeKeeps) {
  for (const uavcli::Outcome outcome :
       {uavcli::Outcome::kSucceeded, uavcli::Outcome::kRanButFailed, uavcli::Outcome::kBadInput}) {
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    std::ofstream(path("report.json")) << "old report\n";
    std::ofstream(path("route.plan")) << "old route\n";
    std::ostringstream err;
    {
      uavcli::OutputFiles f("prog", err);
      f.add("json", path("report.json"), uavcli::Keep::kWhenRan);
      f.add("qgc", path("route.plan"), uavcli::Keep::kOnSuccess);
      f.check();
      f.write(path("report.json"), "new report\n");
      f.write(path("route.plan"), "new route\n");
      // Nothing in place yet: the old files are untouched until the end.
      EXPECT_EQ(slurp(path("report.json")), "old report\n");
      EXPECT_EQ(slurp(path("route.plan")), "old route\n");
      f.finish(outcome);
    }
    const int n = static_cast<int>(outcome);
    switch (outcome) {
      case uavcli::Outcome::kSucceeded:
        EXPECT_EQ(slurp(path("report.json")), "new report\n");
        EXPECT_EQ(slurp(path("route.plan")), "new route\n");
        EXPECT_EQ(err.str(), "");
        break;
      case uavcli::Outcome::kRanButFailed:
        EXPECT_EQ(slurp(path("report.json")), "new report\n");
        EXPECT_FALSE(std::filesystem::exists(path("route.plan")));
        EXPECT_NE(err.str().find("prog: removed '" + path("route.plan") + "' (--qgc)"), std::string::npos)
            << err.str();
        break;
      case uavcli::Outcome::kBadInput:
        EXPECT_FALSE(std::filesystem::exists(path("report.json")));
        EXPECT_FALSE(std::filesystem::exists(path("route.plan")));
        break;
    }
    const std::size_t files_left = listing(dir_).size();
    EXPECT_EQ(files_left, outcome == uavcli::Outcome::kSucceeded ? 2U : (outcome == uavcli::Outcome::kBadInput ? 0U : 1U))
        << n;
  }
}

TEST_F(Outputs, AnOptionNotGivenAddsNoOutput) {
  std::ostringstream err;
  uavcli::OutputFiles f("prog", err);
  f.add_if_set("json", std::nullopt, uavcli::Keep::kWhenRan, true);
  f.add_if_set("svg", path("given.svg"), uavcli::Keep::kWhenRan);
  f.check();
  EXPECT_TRUE(f.has(path("given.svg")));
  f.write(path("given.svg"), "<svg/>");
  EXPECT_EQ(f.finish_with(0), 0);
  EXPECT_EQ(listing(dir_), std::vector<std::string>{"given.svg"});
}

TEST_F(Outputs, AnExceptionEndsTheRunWithNothingKept) {
  std::ofstream(path("x.json")) << "stale\n";
  std::ostringstream err;
  try {
    uavcli::OutputFiles f("prog", err);
    f.add("json", path("x.json"), uavcli::Keep::kWhenRan);
    f.check();
    f.write(path("x.json"), "half");
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(listing(dir_), std::vector<std::string>{});
  EXPECT_NE(err.str().find("removed"), std::string::npos);
  // An output that was never written is not kept either (no empty file).
  {
    uavcli::OutputFiles f("prog", err);
    f.add("svg", path("never.svg"), uavcli::Keep::kWhenRan);
    f.check();
    EXPECT_EQ(f.finish_with(0), 0);
  }
  EXPECT_FALSE(std::filesystem::exists(path("never.svg")));
  // An exit status maps to the outcome; an unknown one is bad input.
  EXPECT_EQ(uavcli::outcome_of_exit_status(0), uavcli::Outcome::kSucceeded);
  EXPECT_EQ(uavcli::outcome_of_exit_status(1), uavcli::Outcome::kRanButFailed);
  EXPECT_EQ(uavcli::outcome_of_exit_status(2), uavcli::Outcome::kBadInput);
  EXPECT_EQ(uavcli::outcome_of_exit_status(134), uavcli::Outcome::kBadInput);
}
