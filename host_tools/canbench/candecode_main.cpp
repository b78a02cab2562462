// diffbot-candecode: decodes a `candump -L` log through the DBC and prints a table, or one JSON object per
// frame. Extended frames that the diffbot DBC does not name are decoded through the VESC DBC (vesc.dbc, the
// VESC motor controllers' frames), so a bus with both reads in one pass.
//
//   candump -L can0 | diffbot-candecode
//   diffbot-candecode --json bench.log > bench.jsonl
//   diffbot-candecode --vesc-dbc my_vesc_ids.dbc bench.log      # VESCs at other controller ids
//
// Exit status: 0 all lines decoded; 1 some lines were malformed (each reported on stderr with its line
// number); 2 bad usage, unreadable log or DBC.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "dbc.hpp"
#include "diffbot/hal/candump.hpp"
#include "frame_decoder.hpp"

#ifndef DIFFBOT_DEFAULT_DBC
#define DIFFBOT_DEFAULT_DBC "firmware/protocol/diffbot.dbc"
#endif
#ifndef DIFFBOT_DEFAULT_VESC_DBC
#define DIFFBOT_DEFAULT_VESC_DBC "firmware/protocol/vesc.dbc"
#endif

namespace {

using namespace diffbot;
namespace dbc = diffbot::tools::dbc;

/// The repository's file when run from its root, else the one of the build's source tree.
std::string default_path(const std::string& relative, const char* built_in) {
  if (std::filesystem::exists(relative)) return relative;
  return built_in;
}

struct Options {
  std::string dbc_path = default_path("firmware/protocol/diffbot.dbc", DIFFBOT_DEFAULT_DBC);
  std::string vesc_dbc_path = default_path("firmware/protocol/vesc.dbc", DIFFBOT_DEFAULT_VESC_DBC);
  bool no_vesc = false;
  std::string log_path = "-";
  bool json = false;
  std::optional<unsigned> controller_id;
  std::optional<unsigned> driver_id;
  std::optional<unsigned> vision_id;

  /// The node ids given on the command line; none: the DBC's identifiers.
  [[nodiscard]] std::optional<protocol::NodeIds> ids() const {
    if (!controller_id && !driver_id && !vision_id) return std::nullopt;
    protocol::NodeIds n;
    if (controller_id) n.controller = static_cast<std::uint8_t>(*controller_id);
    if (driver_id) n.driver = static_cast<std::uint8_t>(*driver_id);
    if (vision_id) n.vision = static_cast<std::uint8_t>(*vision_id);
    return n;
  }
};

void define_cli(CLI::App& app, Options& o) {
  app.add_option("log", o.log_path, "candump -L log file ('-' or none: standard input)");
  app.add_option("--dbc", o.dbc_path, "DBC file")->capture_default_str();
  app.add_option("--vesc-dbc", o.vesc_dbc_path, "DBC of the VESC frames (extended identifiers not in --dbc)")
      ->capture_default_str();
  app.add_flag("--no-vesc", o.no_vesc, "decode with --dbc alone")->excludes("--vesc-dbc");
  app.add_flag("--json", o.json, "one JSON object per frame instead of the table");
  app.add_option("--controller-id", o.controller_id,
                 "controller node id (0..15); default: the DBC's identifiers")
      ->check(CLI::Range(0u, 15u));
  app.add_option("--driver-id", o.driver_id, "driver node id (0..15)")->check(CLI::Range(0u, 15u));
  app.add_option("--vision-id", o.vision_id, "vision node id (0..15)")->check(CLI::Range(0u, 15u));
}

/// Decodes every line of `in` and prints it; 0 all decoded, 1 some lines malformed, 2 a read error.
int decode_log(std::istream& in, const Options& o, const dbc::Database& db,
               const std::optional<dbc::Database>& vesc_db) {
  tools::FrameDecoder decoder(db, o.ids());
  std::optional<tools::FrameDecoder> vesc_decoder;
  if (vesc_db) vesc_decoder.emplace(*vesc_db);
  // The diffbot DBC first: it keeps its meaning for every frame it names; the VESC DBC only adds names
  // for extended frames it does not know.
  const auto decode = [&](const hal::CanFrame& f) {
    tools::DecodedFrame d = decoder.decode(f);
    if (d.message == nullptr && vesc_decoder && (f.flags & hal::kCanFlagExtended))
      d = vesc_decoder->decode(f);
    return d;
  };
  if (!o.json) std::printf("%s\n", tools::table_header().c_str());
  std::string line;
  std::size_t number = 0;
  std::size_t bad = 0;
  while (std::getline(in, line)) {
    ++number;
    if (hal::blank_line(line)) continue;
    std::string error;
    const auto record = hal::parse_candump_line(line, error);
    if (!record) {
      ++bad;
      std::fprintf(stderr, "%s:%zu: %s\n", o.log_path == "-" ? "<stdin>" : o.log_path.c_str(), number,
                   error.c_str());
      continue;
    }
    const tools::DecodedFrame decoded =
        (record->fd || record->error_frame) ? tools::DecodedFrame{} : decode(record->frame);
    if (o.json) {
      std::printf("%s\n", tools::dump_line(tools::to_json(number, *record, decoded)).c_str());
    } else {
      std::printf("%s\n", tools::table_row(*record, decoded).c_str());
    }
  }
  if (in.bad()) {
    std::fprintf(stderr, "diffbot-candecode: read error in %s\n", o.log_path.c_str());
    return 2;
  }
  return bad == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Decode a candump -L log with the diffbot DBC (and VESC frames with the VESC DBC)"};
  Options o;
  define_cli(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    (void)app.exit(e);
    return 2;
  }

  dbc::Database db;
  std::optional<dbc::Database> vesc_db;
  try {
    db = dbc::parse_file(o.dbc_path);
    if (!o.no_vesc) vesc_db = dbc::parse_file(o.vesc_dbc_path);
  } catch (const dbc::DbcError& e) {
    std::fprintf(stderr, "diffbot-candecode: DBC %s\n", e.what());
    return 2;
  }

  std::ifstream file;
  std::istream* in = &std::cin;
  if (o.log_path != "-") {
    file.open(o.log_path);
    if (!file) {
      std::fprintf(stderr, "diffbot-candecode: cannot read log %s\n", o.log_path.c_str());
      return 2;
    }
    in = &file;
  }
  try {
    return decode_log(*in, o, db, vesc_db);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "diffbot-candecode: %s\n", e.what());
    return 2;
  }
}
