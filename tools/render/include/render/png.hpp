#pragma once
// SVG -> PNG through Debian's rsvg-convert (package librsvg2-bin). The tool
// is run directly (posix_spawnp, no shell), so file names need no quoting.
#include <string>

namespace render {

struct PngOptions {
  std::string tool = "rsvg-convert";  // looked up in PATH unless it contains '/'
  int width_px = 0;                   // 0 = the SVG's own size
  std::string background = "white";   // rsvg-convert --background-color
};

// Throws std::runtime_error with a clear message: tool not installed (names
// the Debian package), tool failed (its exit status), output missing.
void svg_file_to_png(const std::string& svg_path, const std::string& png_path, const PngOptions& options = {});

// Writes the SVG text to a temporary file next to png_path, converts it and
// removes the temporary file.
void svg_text_to_png(const std::string& svg_text, const std::string& png_path, const PngOptions& options = {});

// A picture's files: the SVG text to svg_path and, if png_path is not empty,
// its PNG; an empty svg_path writes the PNG only (svg_text_to_png).
void write_svg_and_png(const std::string& svg_text, const std::string& svg_path, const std::string& png_path,
                       const PngOptions& options = {});

}  // namespace render
