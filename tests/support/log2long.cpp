#include "log2long.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace diffbot::test_support {

namespace {

bool parse_hex(const std::string& s, std::uint32_t& v) {
  if (s.empty()) return false;
  v = 0;
  for (const char c : s) {
    int d = -1;
    if (c >= '0' && c <= '9') d = c - '0';
    if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    if (d < 0) return false;
    v = v * 16u + static_cast<std::uint32_t>(d);
  }
  return true;
}

bool parse_line(const std::string& line, Log2LongFrame& out) {
  std::istringstream in(line);
  std::string ts, iface, id, dlc;
  if (!(in >> ts >> iface >> id >> dlc)) return false;
  if (ts.size() < 3 || ts.front() != '(' || ts.back() != ')') return false;
  out.timestamp = ts.substr(1, ts.size() - 2);
  out.interface = iface;
  std::uint32_t v = 0;
  if ((id.size() != 3 && id.size() != 8) || !parse_hex(id, v)) return false;
  out.frame.id = v;
  out.frame.flags = id.size() == 8 ? hal::kCanFlagExtended : hal::kCanFlagNone;
  if (dlc.size() != 3 || dlc.front() != '[' || dlc.back() != ']' || dlc[1] < '0' || dlc[1] > '8')
    return false;
  out.frame.dlc = static_cast<std::uint8_t>(dlc[1] - '0');
  std::string word;
  for (unsigned i = 0; i < out.frame.dlc; ++i) {
    if (!(in >> word)) return false;
    if (i == 0 && word == "remote") {
      out.frame.flags = static_cast<std::uint8_t>(out.frame.flags | hal::kCanFlagRemote);
      return true;
    }
    if (word.size() != 2 || !parse_hex(word, v)) return false;
    out.frame.data[i] = static_cast<std::uint8_t>(v);
  }
  if (out.frame.dlc == 0 && in >> word && word == "remote")
    out.frame.flags = static_cast<std::uint8_t>(out.frame.flags | hal::kCanFlagRemote);
  return true;
}

}  // namespace

std::string find_log2long() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::filesystem::path p = std::filesystem::path(dir.empty() ? "." : dir) / "log2long";
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return {};
}

Log2LongRun run_log2long(const std::string& log_text) {
  Log2LongRun run;
  const std::string exe = find_log2long();
  if (exe.empty()) {
    run.error = "log2long not found";
    return run;
  }
  const auto dir = std::filesystem::temp_directory_path();
  const std::string stem = (dir / ("diffbot_log2long_" + std::to_string(::getpid()))).string();
  const std::string in_path = stem + ".log", err_path = stem + ".err";
  std::ofstream(in_path) << log_text;
  const std::string cmd = "'" + exe + "' < '" + in_path + "' 2> '" + err_path + "'";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) {
    run.error = "popen failed";
    return run;
  }
  std::string line;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) {
    line += buf;
    if (line.empty() || line.back() != '\n') continue;
    line.pop_back();
    Log2LongFrame f;
    if (parse_line(line, f)) {
      run.frames.push_back(f);
    } else {
      run.unreadable.push_back(line);
    }
    line.clear();
  }
  const int st = ::pclose(p);
  run.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream err(err_path);
  std::ostringstream e;
  e << err.rdbuf();
  run.error = e.str();
  std::filesystem::remove(in_path);
  std::filesystem::remove(err_path);
  return run;
}

}  // namespace diffbot::test_support
