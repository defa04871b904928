// uav-plan decode: a candump -L log as decoded signals with units, one line
// per frame, with the receiver's integrity checks (CRC, DLC, counters,
// staleness, route transfers) flagged, and a summary. Exit status: 0 clean
// log, 1 integrity problems found, 2 bad usage or unreadable input.
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include "export/bus_decode.hpp"
#include "export/dbc.hpp"
#include "export/json_writer.hpp"
#include "export/progress.hpp"
#include "hal/candump.hpp"
#include "uavcli/args.hpp"
#include "uavcli/outputs.hpp"

namespace {

constexpr const char* kHelp =
    "usage: uav-plan decode LOG [--dbc FILE] [--id-base HEX] [--json] [--summary-only]\n"
    "\n"
    "Decodes a candump -L log (\"(SSSSSSSSSS.uuuuuu) IFACE ID#DATA\" lines; '#' comments and blank\n"
    "lines are skipped) into one line per frame: time, interface, id, message name and every\n"
    "signal with its unit. Flags what a receiver would reject or notice:\n"
    "  BAD CRC, WRONG DLC, COUNTER GAP / COUNTER REPEAT, STALE (gap longer than the message's stale\n"
    "  timeout, also at the end of the log), UNKNOWN ID, NOT AVAILABLE and OUT OF RANGE values,\n"
    "  ERROR FRAME, and route transfers (HDR, ORIGIN, WP..., END) with their CRC-16.\n"
    "Ends with a summary (counts per problem and per message).\n"
    "\n"
    "options:\n"
    "  --dbc FILE       decode with this DBC instead of the built-in native table\n"
    "                   (StaleTimeoutMs / GenMsgCycleTime, E2EProtected and NotAvailableRaw\n"
    "                   attributes are honoured; hal/dbc/uav_native.dbc is the project's)\n"
    "  --id-base HEX    11-bit id base of the native block (default 0x300; built-in table only)\n"
    "  --json           write one JSON document to stdout instead of text\n"
    "  --summary-only   print only the summary\n"
    "  -h, --help       this text\n"
    "\n"
    "exit status: 0 the log is clean, 1 integrity problems were found (bad CRC, wrong DLC,\n"
    "counter gaps or repeats, stale periods, error frames, failed route transfers, recorder\n"
    "drops, frames with unknown ids), 2 bad usage, unreadable or malformed log (the message\n"
    "names the line), a DBC without messages, or a DBC / id base that matches no frame.\n";

std::uint16_t parse_id_base(const std::string& text) {
  std::string t = text;
  if (t.rfind("0x", 0) == 0 || t.rfind("0X", 0) == 0) {
    t = t.substr(2);
  }
  char* end = nullptr;
  errno = 0;
  const unsigned long v = std::strtoul(t.c_str(), &end, 16);
  if (t.empty() || end == nullptr || *end != '\0' || errno != 0 || v > 0x7FFUL) {
    throw uavcli::UsageError("--id-base: '" + text + "' is not an 11-bit hex id");
  }
  return static_cast<std::uint16_t>(v);
}

}  // namespace

int cmd_decode(int argc, char** argv, uavcli::OutputFiles& /*files: writes only to stdout*/) {
  const uavcli::Args args(argc, argv, {"dbc", "id-base"}, {"json", "summary-only"});
  if (args.help_requested()) {
    std::cout << kHelp;
    return 0;
  }
  args.expect_positional(1, 1, "LOG (a candump -L log file)");
  args.exclusive("dbc", "id-base");
  const std::string log_path = args.positional()[0];
  const bool json = args.flag("json");
  const bool summary_only = args.flag("summary-only");

  uavexport::bus::MessageSet set;
  if (const auto dbc = args.value("dbc")) {
    try {
      const uavexport::DbcDatabase db = uavexport::load_dbc(*dbc);
      if (db.messages.empty()) {
        std::cerr << "uav-plan decode: error: " << *dbc << ": the DBC defines no messages (no BO_ lines): nothing "
                  << "to decode with\n";
        return 2;
      }
      set = uavexport::bus::dbc_message_set(db);
    } catch (const uavexport::DbcError& e) {
      std::cerr << "uav-plan decode: error: " << e.what() << "\n";
      return 2;
    }
  } else {
    const std::uint16_t base = args.value("id-base") ? parse_id_base(*args.value("id-base")) : 0x300;
    try {
      set = uavexport::bus::native_message_set(base);
    } catch (const std::invalid_argument& e) {
      throw uavcli::UsageError(std::string("--id-base: ") + e.what());
    }
  }

  std::ifstream in(log_path, std::ios::binary);
  if (!in) {
    std::cerr << "uav-plan decode: error: cannot open '" << log_path << "': " << std::strerror(errno) << "\n";
    return 2;
  }
  struct stat st {};
  const std::uint64_t total_bytes = ::stat(log_path.c_str(), &st) == 0 ? static_cast<std::uint64_t>(st.st_size) : 0;
  uavexport::ProgressLine progress("decode", total_bytes);

  uavexport::bus::LogDecoder decoder(set);
  uavexport::JsonWriter jw(1);
  if (json) {
    jw.begin_object();
    jw.key("log").string(log_path);
    jw.key("decoder").string(set.description);
    jw.key("frames").begin_array();
  } else if (!summary_only) {
    std::cout << "# " << log_path << " decoded with the " << set.description << "\n";
  }
  std::string line;
  std::uint64_t line_no = 0;
  std::uint64_t bytes = 0;
  while (std::getline(in, line)) {
    ++line_no;
    bytes += line.size() + 1;
    if ((line_no & 0xFFFU) == 0U) {
      progress.update(bytes, std::to_string(line_no) + " lines");
    }
    // candump -d writes its socket drop counter into the log.
    if (line.rfind("DROPCOUNT:", 0) == 0) {
      decoder.note_recorder_drop();
      if (json) {
        jw.begin_object(true).key("recorder").string(line).end_object();
      } else if (!summary_only) {
        std::cout << "[RECORDER DROPPED FRAMES: " << line << "]\n";
      }
      continue;
    }
    hal::candump::LogRecord rec;
    const hal::candump::ParseStatus ps = hal::candump::parse_log_line(line, rec);
    if (hal::candump::is_skip(ps)) {
      continue;
    }
    if (ps != hal::candump::ParseStatus::kOk) {
      progress.finish();
      std::cerr << "uav-plan decode: error: " << log_path << ":" << line_no
                << ": malformed candump line: " << hal::candump::to_string(ps) << "\n";
      return 2;
    }
    const uavexport::bus::DecodedFrame f = decoder.decode(rec.time_us, rec.interface_name(), rec.frame);
    if (json) {
      uavexport::bus::write_frame_json(jw, f);
    } else if (!summary_only) {
      std::cout << uavexport::bus::format_frame_text(f) << "\n";
    }
  }
  if (in.bad()) {
    progress.finish();
    std::cerr << "uav-plan decode: error: read error in '" << log_path << "' after line " << line_no << "\n";
    return 2;
  }
  progress.finish();
  const std::vector<std::string> end_notes = decoder.finish();
  const uavexport::bus::Summary& sum = decoder.summary();
  const bool healthy = sum.healthy();
  if (json) {
    jw.end_array();
    jw.key("end_notes").begin_array();
    for (const std::string& n : end_notes) {
      jw.string(n);
    }
    jw.end_array();
    jw.key("summary");
    uavexport::bus::write_summary_json(jw, sum);
    jw.key("healthy").boolean(healthy);
    jw.end_object();
    std::cout << jw.str() << "\n";
  } else {
    for (const std::string& n : end_notes) {
      std::cout << "[" << n << "]\n";
    }
    std::cout << uavexport::bus::format_summary_text(sum);
  }
  if (sum.nothing_matched()) {
    // Decoding with a set that knows none of the log's ids is bad input (a
    // wrong DBC or id base), not a log with problems.
    std::cerr << "uav-plan decode: error: no frame of " << log_path << " matches a message of the "
              << set.description << " (" << sum.unknown_ids << " frames with unknown ids): wrong "
              << (args.value("dbc") ? "DBC" : "--id-base") << "?\n";
    return 2;
  }
  return healthy ? 0 : 1;
}
