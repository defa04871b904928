// gen_dbc: print, write or check the native-profile DBC / Markdown tables.
//   gen_dbc                          DBC text to stdout (id base 0x300)
//   gen_dbc --output hal/dbc/uav_native.dbc
//   gen_dbc --check hal/dbc/uav_native.dbc    exit 1 if the file differs
//   gen_dbc --markdown [--check docs/bus-protocol.md]  (checks the generated block)
// Exit status: 0 ok, 1 check failed, 2 bad usage or unreadable file.
#include <cstdint>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "hal/protocol/dbc_writer.hpp"
#include "hal/protocol/native.hpp"
#include "uavcli/args.hpp"
#include "uavcli/outputs.hpp"

namespace {

constexpr const char* kUsage =
    "usage: gen_dbc [--base ID] [--markdown] [--output FILE | --check FILE] [--json]\n"
    "  --base ID      11-bit id base of the native block (default 0x300; multiple of 0x40)\n"
    "  --markdown     render the Markdown tables instead of the DBC\n"
    "  --output FILE  write the text to FILE instead of stdout\n"
    "  --check FILE   compare with FILE (for --markdown: the block between the generated\n"
    "                 markers); exit 1 and name the first differing line if they differ\n"
    "  --json         print the check result as JSON\n"
    "\n"
    "exit status: 0 written / the file matches the table, 1 the check found a difference,\n"
    "2 bad usage or an unreadable / unwritable file (a failed run leaves no --output file)\n";

std::uint16_t parse_base(const std::string& text) {
  std::size_t used = 0;
  unsigned long v = 0;
  try {
    v = std::stoul(text, &used, 0);
  } catch (const std::exception&) {
    throw uavcli::UsageError("--base: '" + text + "' is not an integer");
  }
  if (used != text.size()) {
    throw uavcli::UsageError("--base: '" + text + "' is not an integer");
  }
  hal::native::Codec c;
  if (v > 0xFFFFUL || c.set_id_base(static_cast<std::uint16_t>(v)) != hal::native::BaseStatus::kOk) {
    throw uavcli::UsageError("--base: " + text + " must be a multiple of 0x40 between 0x000 and 0x7C0");
  }
  return static_cast<std::uint16_t>(v);
}

bool read_file(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

// Text between the generated markers of a Markdown file (markers excluded,
// one newline after the begin marker dropped).
bool generated_block(const std::string& doc, std::string& out) {
  const std::string b = hal::dbc::kGeneratedMarkerBegin;
  const std::string e = hal::dbc::kGeneratedMarkerEnd;
  const auto pb = doc.find(b);
  if (pb == std::string::npos) {
    return false;
  }
  auto start = pb + b.size();
  if (start < doc.size() && doc[start] == '\n') {
    ++start;
  }
  const auto pe = doc.find(e, start);
  if (pe == std::string::npos) {
    return false;
  }
  out = doc.substr(start, pe - start);
  return true;
}

// 1-based number of the first line where a and b differ; 0 if equal.
std::size_t first_difference(const std::string& a, const std::string& b) {
  if (a == b) {
    return 0;
  }
  std::size_t line = 1;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (a[i] != b[i]) {
      return line;
    }
    if (a[i] == '\n') {
      ++line;
    }
  }
  return line;
}

int run(int argc, char** argv, uavcli::OutputFiles& files) {
  const uavcli::Args args(argc, argv, {"base", "output", "check"}, {"markdown", "json"});
  if (args.help_requested()) {
    std::cout << kUsage;
    return 0;
  }
  args.expect_positional(0, 0, "");
  args.exclusive("output", "check");
  files.add_if_set("output", args.value("output"), uavcli::Keep::kOnSuccess);
  files.check();
  const std::uint16_t base = args.value("base") ? parse_base(*args.value("base")) : hal::native::kDefaultIdBase;
  const bool markdown = args.flag("markdown");
  const std::string text = markdown ? hal::dbc::native_markdown_tables(base) : hal::dbc::native_dbc_text(base);

  if (const auto path = args.value("check")) {
    std::string file;
    if (!read_file(*path, file)) {
      std::cerr << "gen_dbc: error: cannot read " << *path << "\n";
      return 2;
    }
    std::string compared = file;
    if (markdown && !generated_block(file, compared)) {
      std::cerr << "gen_dbc: error: " << *path << " has no generated block (markers missing)\n";
      return 2;
    }
    const std::size_t diff = first_difference(compared, text);
    if (args.flag("json")) {
      std::cout << "{\"file\": \"" << *path << "\", \"equal\": " << (diff == 0 ? "true" : "false")
                << ", \"first_differing_line\": " << diff << "}\n";
    }
    if (diff != 0) {
      std::cerr << "gen_dbc: " << *path << " differs from the table at line " << diff
                << " (regenerate with gen_dbc" << (markdown ? " --markdown" : "") << ")\n";
      return 1;
    }
    return 0;
  }
  if (const auto path = args.value("output")) {
    files.write(*path, text);  // put in place by files.finish_with(0)
    return 0;
  }
  std::cout << text;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  uavcli::OutputFiles files("gen_dbc", std::cerr);
  int status = 2;
  try {
    status = run(argc - 1, argv + 1, files);
  } catch (const uavcli::UsageError& e) {
    std::cerr << "gen_dbc: error: " << e.what() << "\n" << kUsage;
  } catch (const std::exception& e) {
    std::cerr << "gen_dbc: error: " << e.what() << "\n";
  }
  return files.finish_with(status);
}
