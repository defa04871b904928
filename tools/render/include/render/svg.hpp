#pragma once
// Minimal SVG 1.1 document builder: well-formed by construction (every
// element closed, attribute values and text escaped), deterministic (numbers
// through uavexport::fixed). Host tools only.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace render {

using Attrs = std::vector<std::pair<std::string, std::string>>;

// Namespace of the uav:* metadata attributes (contour levels, map transform, ...).
inline constexpr const char* kMetadataNamespace = "urn:x-uav-route-planner:svg-metadata";

// Escapes & < > " ' for attribute values and text content; drops control
// characters that XML 1.0 forbids (everything below 0x20 except tab, LF, CR).
[[nodiscard]] std::string xml_escape(std::string_view text);

// Number for coordinates: 2 decimals, trailing zeros trimmed.
[[nodiscard]] std::string num(double v);
[[nodiscard]] std::string num(double v, int decimals);

class SvgDocument {
 public:
  // width/height in px; the viewBox is 0 0 width height.
  SvgDocument(double width_px, double height_px);

  void open(std::string_view tag, const Attrs& attrs = {});
  void close(std::string_view tag);  // must match the innermost open element
  void leaf(std::string_view tag, const Attrs& attrs);
  void text_element(std::string_view tag, const Attrs& attrs, std::string_view text);
  void comment(std::string_view text);
  // Raw <style> block content (CSS); escaped as text.
  void style(std::string_view css);

  // Closes <svg> and returns the document; throws std::logic_error if an
  // element other than the root is still open.
  [[nodiscard]] std::string finish();

 private:
  void indent();
  // Indentation, "<tag" and the escaped attributes; the caller ends the tag.
  void start_tag(std::string_view tag, const Attrs& attrs);
  std::string out_;
  std::vector<std::string> open_;
  bool finished_ = false;
};

// Path data builder: "M x y L x y ... Z" with fixed formatting.
class PathData {
 public:
  PathData& move_to(double x, double y);
  PathData& line_to(double x, double y);
  // SVG elliptical arc with equal radii.
  PathData& arc_to(double r, bool large_arc, bool sweep, double x, double y);
  PathData& close();
  [[nodiscard]] const std::string& str() const { return d_; }
  [[nodiscard]] bool empty() const { return d_.empty(); }

 private:
  std::string d_;
};

// "x1,y1 x2,y2 ..." for <polyline points=...>.
[[nodiscard]] std::string points_attr(const std::vector<std::pair<double, double>>& pts);

}  // namespace render
