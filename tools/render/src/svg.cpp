#include "render/svg.hpp"

#include <cmath>
#include <stdexcept>

#include "export/format.hpp"

namespace render {

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (c < 0x20U && ch != '\t' && ch != '\n' && ch != '\r') {
          break;  // not allowed in XML 1.0
        }
        out.push_back(ch);
    }
  }
  return out;
}

std::string num(double v) {
  return num(v, 2);
}

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument("SVG: non-finite coordinate");
  }
  return uavexport::fixed_trim(v, decimals);
}

SvgDocument::SvgDocument(double width_px, double height_px) {
  out_ = "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n";
  // Machine-readable facts (levels, transforms, indices) go into attributes of
  // our own namespace: SVG 1.1 allows foreign-namespace attributes, data-* it does not.
  out_ += std::string("<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:uav=\"") + kMetadataNamespace +
          "\" version=\"1.1\" width=\"" + num(width_px) + "\" height=\"" + num(height_px) + "\" viewBox=\"0 0 " +
          num(width_px) + " " + num(height_px) + "\">\n";
  open_.emplace_back("svg");
}

void SvgDocument::indent() {
  out_.append(open_.size() * 2, ' ');
}

void SvgDocument::start_tag(std::string_view tag, const Attrs& attrs) {
  if (finished_) {
    throw std::logic_error("SVG: document already finished");
  }
  indent();
  out_ += "<";
  out_ += tag;
  for (const auto& [k, v] : attrs) {
    out_ += std::string(" ") + k + "=\"" + xml_escape(v) + "\"";
  }
}

void SvgDocument::open(std::string_view tag, const Attrs& attrs) {
  start_tag(tag, attrs);
  out_ += ">\n";
  open_.emplace_back(tag);
}

void SvgDocument::close(std::string_view tag) {
  if (open_.size() < 2 || open_.back() != tag) {
    throw std::logic_error(std::string("SVG: close(") + std::string(tag) + ") does not match the open element");
  }
  open_.pop_back();
  indent();
  out_ += "</";
  out_ += tag;
  out_ += ">\n";
}

void SvgDocument::leaf(std::string_view tag, const Attrs& attrs) {
  start_tag(tag, attrs);
  out_ += "/>\n";
}

void SvgDocument::text_element(std::string_view tag, const Attrs& attrs, std::string_view text) {
  start_tag(tag, attrs);
  out_ += '>';
  out_ += xml_escape(text);
  out_ += "</";
  out_ += tag;
  out_ += ">\n";
}

void SvgDocument::comment(std::string_view text) {
  std::string t(text);
  // "--" is not allowed inside an XML comment.
  for (std::size_t p = t.find("--"); p != std::string::npos; p = t.find("--", p)) {
    t.replace(p, 2, "- -");
  }
  indent();
  out_ += std::string("<!-- ") + xml_escape(t) + " -->\n";
}

void SvgDocument::style(std::string_view css) {
  text_element("style", {{"type", "text/css"}}, css);
}

std::string SvgDocument::finish() {
  if (finished_) {
    throw std::logic_error("SVG: document already finished");
  }
  if (open_.size() != 1) {
    throw std::logic_error(std::string("SVG: element <") + open_.back() + "> left open");
  }
  open_.clear();
  out_ += "</svg>\n";
  finished_ = true;
  return out_;
}

PathData& PathData::move_to(double x, double y) {
  if (!d_.empty()) {
    d_ += ' ';
  }
  d_ += 'M';
  d_ += num(x);
  d_ += ' ';
  d_ += num(y);
  return *this;
}

PathData& PathData::line_to(double x, double y) {
  d_ += " L";
  d_ += num(x);
  d_ += ' ';
  d_ += num(y);
  return *this;
}

PathData& PathData::arc_to(double r, bool large_arc, bool sweep, double x, double y) {
  d_ += " A";
  d_ += num(r);
  d_ += ' ';
  d_ += num(r);
  d_ += " 0 ";
  d_ += large_arc ? "1 " : "0 ";
  d_ += sweep ? "1 " : "0 ";
  d_ += num(x);
  d_ += ' ';
  d_ += num(y);
  return *this;
}

PathData& PathData::close() {
  d_ += " Z";
  return *this;
}

std::string points_attr(const std::vector<std::pair<double, double>>& pts) {
  std::string s;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i > 0) {
      s += ' ';
    }
    s += num(pts[i].first);
    s += ',';
    s += num(pts[i].second);
  }
  return s;
}

}  // namespace render
