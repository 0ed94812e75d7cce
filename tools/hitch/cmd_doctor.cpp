// `hitch doctor --deployment FILE`: the pre-flight check a vehicle engineer runs before engaging.
// Each item is PASS, WARN or FAIL, and every WARN and FAIL says the command that fixes it. The
// exit status is 0 only when nothing failed (1 otherwise; 2 for a deployment file that cannot
// be read). Nothing here can hang: serial lines are opened non-blocking and listened to for a
// bounded time, `ip` runs under `timeout`, everything else is a file under /sys or /proc or
// one system call. DDS Security identities are verified as the processes verify them at start. What it checks and why: docs/deployment.md, "Pre-flight check".
#include <fmt/core.h>
#include <fmt/ranges.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/timex.h>
#include <sys/utsname.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "components/gps/nmea_framer.hpp"
#include "components/gps/nmea_parser.hpp"
#include "components/gps/receiver_fix.hpp"
#include "components/gps/satellite_view.hpp"
#include "components/gps/serial_port.hpp"
#include "components/vehicle_io/io_settings.hpp"
#include "framework/can/socketcan_transport.hpp"
#include "framework/dds/security/identity.hpp"
#include "tools/hitch/command_registry.hpp"

namespace {

namespace fs = std::filesystem;
using hitch::vehicle_io::VehicleIoSettings;

enum class Verdict { kPass, kWarn, kFail };

struct Report {
  int passed = 0, warned = 0, failed = 0;

  void item(Verdict verdict, const std::string& what, const std::string& fix = {}) {
    const char* tag = verdict == Verdict::kPass ? "PASS" : verdict == Verdict::kWarn ? "WARN" : "FAIL";
    fmt::print("{}  {}\n", tag, what);
    if (verdict != Verdict::kPass && !fix.empty()) fmt::print("      fix: {}\n", fix);
    (verdict == Verdict::kPass ? passed : verdict == Verdict::kWarn ? warned : failed) += 1;
  }
};

// What the deployment says the vehicle should look like, beyond `io`.
struct Expectations {
  std::string dbc_path = "schemas/hitch.dbc";
  int can_bitrate = 0;         // io.can.bitrate; 0: not checked
  int can_restart_ms = -1;     // io.can.restart_ms; -1: not checked
  int can_txqueuelen = 0;      // io.can.txqueuelen; 0: not checked
  double gps_rate_hz = 10.0;   // io.gps.rate_hz
  std::vector<std::string> gps_sentences{"GGA", "GST"};
  double listen_s = 3.0;
  int fifo_priority = 0;
  bool lock_memory = false;
  std::string dds_interface;
  std::string dds_security_dir;  // dds.security_dir: DDS Security on
  std::string log_dir = "/var/log/hitch";
  double min_free_disk_mb = 1024.0;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string where(const std::string& file, const YAML::Node& node, const std::string& key) {
  return fmt::format("{}:{}: {}", file, node.Mark().line >= 0 ? node.Mark().line + 1 : 0, key);
}

// The deployment's expectations; false with "file:line: key: message" on a bad value.
bool read_expectations(const std::string& file, const YAML::Node& root, Expectations& e, std::string& error) {
  try {
    if (const YAML::Node rt = root["realtime"]) {
      if (rt["fifo_priority"]) e.fifo_priority = rt["fifo_priority"].as<int>();
      if (rt["lock_memory"]) e.lock_memory = rt["lock_memory"].as<bool>();
    }
    const YAML::Node can = root["io"]["can"];
    if (can["bitrate"]) e.can_bitrate = can["bitrate"].as<int>();
    if (can["restart_ms"]) e.can_restart_ms = can["restart_ms"].as<int>();
    if (can["txqueuelen"]) e.can_txqueuelen = can["txqueuelen"].as<int>();
    const YAML::Node gps = root["io"]["gps"];
    if (gps["rate_hz"]) e.gps_rate_hz = gps["rate_hz"].as<double>();
    if (gps["sentences"]) e.gps_sentences = gps["sentences"].as<std::vector<std::string>>();
    if (const YAML::Node dds = root["dds"]; dds && dds.IsMap() && dds["security_dir"]) {
      e.dds_security_dir = dds["security_dir"].as<std::string>();
    }
    if (const YAML::Node p = root["preflight"]) {
      if (p["dbc"]) e.dbc_path = p["dbc"].as<std::string>();
      if (p["listen_s"]) e.listen_s = p["listen_s"].as<double>();
      if (p["dds_interface"]) e.dds_interface = p["dds_interface"].as<std::string>();
      if (p["log_dir"]) e.log_dir = p["log_dir"].as<std::string>();
      if (p["min_free_disk_mb"]) e.min_free_disk_mb = p["min_free_disk_mb"].as<double>();
    }
  } catch (const YAML::Exception& failure) {
    error = fmt::format("{}:{}: {}", file, failure.mark.line + 1, failure.msg);
    return false;
  }
  if (e.listen_s <= 0.0 || e.listen_s > 30.0) {
    error = where(file, root["preflight"]["listen_s"], "preflight.listen_s") + ": must be in (0, 30]";
    return false;
  }
  return true;
}

// Runs a command under `timeout`, so a wedged tool cannot hang the check; its stdout.
bool run_bounded(const std::string& command, std::string& out) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(("timeout 3 " + command + " 2>/dev/null").c_str(), "r"), ::pclose);
  if (!pipe) return false;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe.get())) > 0) out.append(buffer.data(), n);
  return !out.empty();
}

// The DBC's bus rate: the network attribute `BA_ "Baudrate" N;` (Vector's name for it).
int dbc_baudrate(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    int rate = 0;
    if (std::sscanf(line.c_str(), "BA_ \"Baudrate\" %d;", &rate) == 1) return rate;
  }
  return 0;
}

void check_can(const VehicleIoSettings& io, const Expectations& e, Report& r) {
  if (io.can.backend != hitch::vehicle_io::CanBackend::kSocketCan) {
    r.item(Verdict::kWarn, fmt::format("can: the deployment uses the userspace broker ({}), not a vehicle bus", io.can.socket_path),
           "set io.can.backend: socketcan and io.can.interface: can0 for the vehicle");
    return;
  }
  const std::string& name = io.can.interface_name;
  const int dbc_rate = dbc_baudrate(e.dbc_path);
  if (!fs::exists(e.dbc_path)) {
    r.item(Verdict::kFail, fmt::format("can: the DBC {} does not exist", e.dbc_path),
           "deployments/vehicle/install.sh installs it as /usr/local/share/hitch/hitch.dbc; or set preflight.dbc");
  } else if (dbc_rate == 0) {
    r.item(Verdict::kWarn, fmt::format("can: the DBC {} names no bus rate (BA_ \"Baudrate\")", e.dbc_path),
           "add BA_DEF_ \"Baudrate\" INT 10000 1000000; and BA_ \"Baudrate\" 500000; to the DBC");
  }
  if (e.can_bitrate > 0 && dbc_rate > 0 && dbc_rate != e.can_bitrate) {
    r.item(Verdict::kFail, fmt::format("can: io.can.bitrate {} but the DBC {} says {}", e.can_bitrate, e.dbc_path, dbc_rate),
           fmt::format("set io.can.bitrate: {} (every node on the bus runs the DBC's rate)", dbc_rate));
  }
  if (!hitch::can::socketcan_available()) {
    r.item(Verdict::kFail, fmt::format("can: this kernel has no AF_CAN support (socket(PF_CAN): {}): {} cannot be opened",
                                       std::strerror(EAFNOSUPPORT), name),
           "modprobe can-raw (Debian's kernels ship it); a custom kernel needs CONFIG_CAN and CONFIG_CAN_RAW");
  } else {
    r.item(Verdict::kPass, "can: the kernel has AF_CAN");
  }
  const fs::path sys = fs::path("/sys/class/net") / name;
  if (!fs::exists(sys)) {
    r.item(Verdict::kFail, fmt::format("can: no interface {}", name),
           fmt::format("plug in the CAN adapter and check `dmesg | grep -i can`; `ip -details link show` lists the "
                       "interfaces (io.can.interface names {})", name));
    return;
  }
  if (read_text(sys / "type") != "280") {
    r.item(Verdict::kFail, fmt::format("can: {} is not a CAN interface (ARPHRD {})", name, read_text(sys / "type")),
           "set io.can.interface to the CAN adapter's interface (ip -details link show)");
    return;
  }
  const unsigned long flags = std::strtoul(read_text(sys / "flags").c_str(), nullptr, 16);
  if ((flags & 0x1) == 0) {
    r.item(Verdict::kFail, fmt::format("can: {} is down", name),
           fmt::format("networkctl up {} (deployments/vehicle/80-can0.network configures it at boot)", name));
  } else {
    r.item(Verdict::kPass, fmt::format("can: {} is up", name));
  }
  const int txqueuelen = std::atoi(read_text(sys / "tx_queue_len").c_str());
  if (e.can_txqueuelen > 0 && txqueuelen != e.can_txqueuelen) {
    r.item(Verdict::kWarn, fmt::format("can: {} txqueuelen {} (the deployment says {}: a long queue holds stale commands in an outage)",
                                       name, txqueuelen, e.can_txqueuelen),
           fmt::format("ip link set {} txqueuelen {}", name, e.can_txqueuelen));
  } else {
    r.item(Verdict::kPass, fmt::format("can: {} txqueuelen {}", name, txqueuelen));
  }
  std::string json;
  if (!run_bounded("ip -details -json link show dev " + name, json)) {
    r.item(Verdict::kWarn, "can: `ip -details -json link show` gave nothing: bitrate, restart-ms and state not checked",
           "apt install iproute2");
    return;
  }
  const nlohmann::json parsed = nlohmann::json::parse(json, nullptr, false);
  const nlohmann::json data =
      parsed.is_array() && !parsed.empty() ? parsed[0].value("linkinfo", nlohmann::json::object()).value("info_data", nlohmann::json::object())
                                           : nlohmann::json::object();
  const int bitrate = data.value("bittiming", nlohmann::json::object()).value("bitrate", 0);
  const int restart_ms = data.value("restart_ms", -1);
  const std::string state = data.value("state", std::string("unknown"));
  const std::string set_link = fmt::format("ip link set {0} down && ip link set {0} type can bitrate {1} restart-ms {2} && ip link set {0} up",
                                           name, e.can_bitrate > 0 ? e.can_bitrate : 500000, e.can_restart_ms >= 0 ? e.can_restart_ms : 20);
  if (e.can_bitrate > 0 && bitrate != e.can_bitrate) {
    r.item(Verdict::kFail, fmt::format("can: {} runs at {} bit/s, the deployment says {}", name, bitrate, e.can_bitrate), set_link);
  } else {
    r.item(Verdict::kPass, fmt::format("can: {} bitrate {}", name, bitrate));
  }
  if (restart_ms == 0) {
    r.item(Verdict::kWarn, fmt::format("can: {} restart-ms 0: after a bus-off only hitch's own restart (1 s, CAP_NET_ADMIN) brings it back", name),
           set_link);
  } else if (e.can_restart_ms >= 0 && restart_ms != e.can_restart_ms) {
    r.item(Verdict::kWarn, fmt::format("can: {} restart-ms {}, the deployment says {}", name, restart_ms, e.can_restart_ms), set_link);
  } else {
    r.item(Verdict::kPass, fmt::format("can: {} restart-ms {}", name, restart_ms));
  }
  if (state == "ERROR-ACTIVE") {
    r.item(Verdict::kPass, fmt::format("can: {} controller error-active", name));
  } else if (state == "ERROR-WARNING" || state == "ERROR-PASSIVE") {
    r.item(Verdict::kWarn, fmt::format("can: {} controller {}: frames are failing on the bus", name, state),
           "check the termination (60 ohm between CAN_H and CAN_L with the bus off) and the wiring; `candump -e can0,0:0,#FFFFFFFF` shows the errors");
  } else {
    r.item(Verdict::kFail, fmt::format("can: {} controller {}", name, state),
           fmt::format("check the wiring and the other nodes, then `ip link set {} type can restart`", name));
  }
}

// Processes other than this one that hold the device open (ModemManager, gpsd, a terminal).
std::vector<std::string> other_openers(const fs::path& device) {
  std::vector<std::string> found;
  std::error_code ec;
  const fs::path target = fs::canonical(device, ec);
  if (ec) return found;
  for (const auto& process : fs::directory_iterator("/proc", ec)) {
    const std::string pid = process.path().filename();
    if (pid.find_first_not_of("0123456789") != std::string::npos || pid == std::to_string(::getpid())) continue;
    std::error_code fd_ec;
    for (const auto& fd : fs::directory_iterator(process.path() / "fd", fd_ec)) {
      std::error_code link_ec;
      if (fs::read_symlink(fd.path(), link_ec) == target) {
        found.push_back(read_text(process.path() / "comm") + " (pid " + pid + ")");
        break;
      }
    }
  }
  return found;
}

void check_receiver(const char* which, const hitch::gps::SerialGpsConfig& config, const Expectations& e, Report& r) {
  const std::string& path = config.device_path;
  const std::string prefix = fmt::format("gps {} {}", which, path);
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    r.item(Verdict::kFail, prefix + ": no such device",
           "plug in the receiver; `udevadm info -q property -n /dev/ttyACM0 | grep ID_SERIAL_SHORT` gives the serial number "
           "for deployments/vehicle/99-hitch-gps.rules (then `udevadm control --reload && udevadm trigger`)");
    return;
  }
  if (fs::is_directory(status) || !fs::is_character_file(status)) {
    r.item(Verdict::kFail, prefix + (fs::is_directory(status) ? ": is a directory, not a serial device" : ": is not a character device"),
           "point io.gps." + std::string(which) + " at the receiver's tty (or its udev link /dev/gps-" + which + ")");
    return;
  }
  r.item(Verdict::kPass, prefix + ": present");
  if (const auto openers = other_openers(path); !openers.empty()) {
    std::string list;
    for (const auto& o : openers) list += (list.empty() ? "" : ", ") + o;
    r.item(Verdict::kFail, prefix + ": also open in " + list,
           "stop it (`systemctl stop ModemManager gpsd`); the udev rules set ID_MM_DEVICE_IGNORE so ModemManager leaves it alone");
  }
  hitch::gps::SerialPort port;
  if (const int error = port.open(path.c_str(), config.baud); error != 0) {
    r.item(Verdict::kFail, fmt::format("{}: {}: {}", prefix, port.failed_step(), std::strerror(error)),
           error == EBUSY ? "another process holds it exclusively: `fuser -v " + path + "`"
           : error == EACCES ? "add the service user to group dialout (the udev rules give the group)"
                             : "check the device (`dmesg | tail`)");
    return;
  }
  r.item(Verdict::kPass, fmt::format("{}: opened exclusively at {} baud", prefix, config.baud));
  // Listen for a bounded time: never longer than listen_s, whatever the line does.
  hitch::gps::NmeaFramer framer;
  hitch::gps::Sentence sentence;
  std::map<std::string, int> by_type;
  int good = 0, bad = 0, epochs = 0;  // epochs: fixes (GGA or GNS), one per epoch
  hitch::gps::FixEpochFilter epoch_filter;
  hitch::gps::SatelliteView sky;  // from GSV, when the receiver sends it
  hitch::gps::FixQuality quality = hitch::gps::FixQuality::kInvalid;
  std::array<std::uint8_t, 1024> buffer{};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(e.listen_s);
  while (std::chrono::steady_clock::now() < deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (port.wait_readable(static_cast<int>(std::max<long>(1, left.count()))) <= 0) continue;
    const auto got = port.read_some(buffer);
    if (got.kind == hitch::gps::SerialReadResult::Kind::kError || got.kind == hitch::gps::SerialReadResult::Kind::kEndOfFile) break;
    if (got.kind != hitch::gps::SerialReadResult::Kind::kData) continue;
    framer.feed(std::span<const std::uint8_t>(buffer.data(), got.bytes), [&](const hitch::gps::FramedLine& line) {
      if (line.kind != hitch::gps::FramedLineKind::kComplete ||
          hitch::gps::parse_nmea_sentence(line.text, sentence).status != hitch::gps::NmeaStatus::kOk) {
        ++bad;
        return;
      }
      ++good;
      sky.update(sentence);
      const std::string type(line.text.substr(3, std::min<std::size_t>(3, line.text.size() - 3)));
      ++by_type[type];
      if (const auto fix = hitch::gps::fix_sentence(sentence); fix && !epoch_filter.repeats_epoch(*fix)) {
        ++epochs;
        quality = fix->quality;
      }
    });
  }
  if (good == 0) {
    if (framer.garbage_bytes() > 0 || bad > 0) {
      r.item(Verdict::kFail, fmt::format("{}: {} bytes of garbage and no NMEA in {:.0f} s at {} baud: the receiver talks at another baud",
                                         prefix, framer.garbage_bytes() + static_cast<std::uint64_t>(bad), e.listen_s, config.baud),
             fmt::format("set the receiver's UART to {} baud (docs/gps.md, receiver configuration) or io.gps.baud to its rate", config.baud));
    } else {
      r.item(Verdict::kFail, fmt::format("{}: silent for {:.0f} s", prefix, e.listen_s),
             "enable its NMEA output on this port (docs/gps.md, receiver configuration); check the cable");
    }
    return;
  }
  std::string missing;
  for (const auto& type : e.gps_sentences) {
    if (by_type.count(type) == 0) missing += (missing.empty() ? "" : ", ") + type;
  }
  if (!missing.empty()) {
    r.item(Verdict::kFail, fmt::format("{}: no {} in {:.0f} s", prefix, missing, e.listen_s),
           "enable them on the receiver (docs/gps.md: CFG-MSGOUT on a u-blox, setNMEAOutput on a Septentrio)");
  } else {
    r.item(Verdict::kPass, fmt::format("{}: streams {} ({} sentences, {} refused)", prefix,
                                       fmt::format("{}", fmt::join(e.gps_sentences, ", ")), good, bad));
  }
  const double rate = epochs / e.listen_s;
  if (rate < 0.8 * e.gps_rate_hz) {
    r.item(Verdict::kFail, fmt::format("{}: fixes (GGA/GNS) at {:.1f} Hz, the deployment expects {:.0f} Hz", prefix, rate, e.gps_rate_hz),
           "set the navigation rate (CFG-RATE-MEAS on a u-blox) and check the bandwidth at this baud (docs/gps.md)");
  } else {
    r.item(Verdict::kPass, fmt::format("{}: fixes (GGA/GNS) at {:.1f} Hz", prefix, rate));
  }
  if (quality == hitch::gps::FixQuality::kRtkFixed) {
    r.item(Verdict::kPass, prefix + ": RTK fixed");
  } else {
    r.item(quality == hitch::gps::FixQuality::kRtkFloat ? Verdict::kWarn : Verdict::kFail,
           fmt::format("{}: fix quality {} (not RTK fixed)", prefix, static_cast<int>(quality)),
           "check the RTCM corrections reach the receiver (docs/gps.md, corrections) and the sky view");
  }
  if (sky.complete_sets() > 0) {
    // The sky view per constellation; RTK needs at least 5 satellites with a signal.
    std::string view;
    int with_signal = 0;
    for (std::size_t c = 0; c < hitch::gps::kConstellationCount; ++c) {
      const auto constellation = static_cast<hitch::gps::Constellation>(c);
      const hitch::gps::ConstellationSky s = sky.sky(constellation);
      if (s.in_view == 0) continue;
      with_signal += s.with_signal;
      view += fmt::format("{}{} {} ({} with signal, SNR mean {:.0f}, max {} dB-Hz)", view.empty() ? "" : ", ",
                          hitch::gps::to_string(constellation), s.in_view, s.with_signal, s.mean_snr_dbhz, s.max_snr_dbhz);
    }
    if (with_signal >= 5) {
      r.item(Verdict::kPass, fmt::format("{}: sky {}", prefix, view.empty() ? "empty" : view));
    } else {
      r.item(Verdict::kWarn, fmt::format("{}: sky {}: {} satellites with a signal, RTK needs 5", prefix,
                                         view.empty() ? "empty" : view, with_signal),
             "give the antenna an open sky (no roof, cab or implement above it); check its cable");
    }
  }
}

bool has_capability(int bit) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("CapEff:", 0) == 0) return ((std::stoull(line.substr(7), nullptr, 16) >> bit) & 1ULL) != 0;
  }
  return false;
}

void check_realtime(const Expectations& e, Report& r) {
  constexpr int kCapIpcLock = 14, kCapSysNice = 23;
  rlimit limit{};
  ::getrlimit(RLIMIT_RTPRIO, &limit);
  const std::string unit_hint = "run it as the systemd unit (deployments/vehicle/hitch-vehicle.service: LimitRTPRIO=90, "
                                "AmbientCapabilities=CAP_SYS_NICE) or add `hitch - rtprio 90` to /etc/security/limits.d/hitch.conf";
  if (e.fifo_priority > 0) {
    if (static_cast<long long>(limit.rlim_cur) >= e.fifo_priority || has_capability(kCapSysNice)) {
      r.item(Verdict::kPass, fmt::format("realtime: SCHED_FIFO {} allowed (RLIMIT_RTPRIO {}{})", e.fifo_priority,
                                         limit.rlim_cur == RLIM_INFINITY ? "unlimited" : std::to_string(limit.rlim_cur),
                                         has_capability(kCapSysNice) ? ", CAP_SYS_NICE" : ""));
    } else {
      r.item(Verdict::kFail, fmt::format("realtime: RLIMIT_RTPRIO {} < priority {} and no CAP_SYS_NICE (for this shell)",
                                         limit.rlim_cur, e.fifo_priority), unit_hint);
    }
  }
  ::getrlimit(RLIMIT_MEMLOCK, &limit);
  if (e.lock_memory) {
    if (limit.rlim_cur == RLIM_INFINITY || has_capability(kCapIpcLock)) {
      r.item(Verdict::kPass, "realtime: mlockall allowed (RLIMIT_MEMLOCK unlimited or CAP_IPC_LOCK)");
    } else {
      r.item(Verdict::kFail, fmt::format("realtime: RLIMIT_MEMLOCK {} KiB and no CAP_IPC_LOCK: mlockall will fail", limit.rlim_cur / 1024),
             "LimitMEMLOCK=infinity in the unit, or `hitch - memlock unlimited` in /etc/security/limits.d/hitch.conf");
    }
  }
  utsname name{};
  ::uname(&name);
  const bool rt = read_text("/sys/kernel/realtime") == "1" || std::strstr(name.version, "PREEMPT_RT") != nullptr;
  if (rt) {
    r.item(Verdict::kPass, fmt::format("kernel: PREEMPT_RT ({})", name.release));
  } else {
    r.item(Verdict::kWarn, fmt::format("kernel: {} is not PREEMPT_RT: the 10 ms tick's tail is not bounded", name.release),
           "apt install linux-image-rt-amd64 and boot it (docs/deployment.md)");
  }
  std::set<std::string> governors;
  std::error_code ec;
  for (const auto& cpu : fs::directory_iterator("/sys/devices/system/cpu", ec)) {
    const fs::path governor = cpu.path() / "cpufreq" / "scaling_governor";
    if (fs::exists(governor)) governors.insert(read_text(governor));
  }
  if (governors.empty()) {
    r.item(Verdict::kPass, "cpu: no cpufreq governor (the frequency is not scaled by the kernel)");
  } else if (governors == std::set<std::string>{"performance"}) {
    r.item(Verdict::kPass, "cpu: governor performance");
  } else {
    r.item(Verdict::kWarn, fmt::format("cpu: governor {}: frequency changes add latency", *governors.begin()),
           "cpupower frequency-set -g performance (package linux-cpupower), or the kit's hitch-cpu-performance.service");
  }
  timex t{};
  const int clock_state = ::adjtimex(&t);
  if (clock_state == TIME_ERROR || (t.status & STA_UNSYNC) != 0) {
    r.item(Verdict::kWarn, "clock: the system clock is not synchronised (logs and DDS stamps use it; control does not)",
           "systemctl enable --now chrony (docs/deployment.md: chrony with the receiver's PPS)");
  } else {
    r.item(Verdict::kPass, fmt::format("clock: synchronised (estimated error {} us)", t.esterror));
  }
}

void check_dds_and_disk(const Expectations& e, Report& r) {
  if (!e.dds_interface.empty()) {
    const fs::path sys = fs::path("/sys/class/net") / e.dds_interface;
    const unsigned long flags = std::strtoul(read_text(sys / "flags").c_str(), nullptr, 16);
    if (!fs::exists(sys)) {
      r.item(Verdict::kFail, "dds: no interface " + e.dds_interface, "set preflight.dds_interface to the vehicle network's interface (ip link)");
    } else if ((flags & 0x1) == 0) {
      r.item(Verdict::kFail, "dds: " + e.dds_interface + " is down", "networkctl up " + e.dds_interface);
    } else if ((flags & 0x1000) == 0) {
      r.item(Verdict::kWarn, "dds: " + e.dds_interface + " has no multicast: discovery needs unicast peers",
             "list the peers in the Cyclone DDS configuration (framework/dds/cyclonedds-loopback.xml shows how)");
    } else {
      r.item(Verdict::kPass, "dds: " + e.dds_interface + " up with multicast");
    }
  }
  if (!e.dds_security_dir.empty()) {
    // The identities of the two processes on the vehicle, checked as they will be at start.
    for (const char* role : {"graph", "standby"}) {
      const std::string dir = (fs::path(e.dds_security_dir) / role).string();
      std::string error;
      if (const auto identity = hitch::dds::security::verify_identity(dir, error)) {
        r.item(Verdict::kPass, fmt::format("dds security: {} is {} (permissions until {})", dir, identity->subject,
                                           identity->permissions_until));
      } else {
        r.item(Verdict::kFail, "dds security: " + error,
               fmt::format("hitch security init (docs/security.md) writes {}; the files must be readable by the user hitch", dir));
      }
    }
  }
  struct statvfs fsinfo{};
  fs::path dir = e.log_dir;
  while (!dir.empty() && !fs::exists(dir)) dir = dir.parent_path();
  if (dir.empty() || ::statvfs(dir.c_str(), &fsinfo) != 0) {
    r.item(Verdict::kFail, "logs: cannot stat " + e.log_dir, "mkdir -p " + e.log_dir);
    return;
  }
  const double free_mb = static_cast<double>(fsinfo.f_bavail) * static_cast<double>(fsinfo.f_frsize) / (1024.0 * 1024.0);
  if (free_mb < e.min_free_disk_mb) {
    r.item(Verdict::kFail, fmt::format("logs: {:.0f} MiB free under {} (at least {:.0f} needed)", free_mb, e.log_dir, e.min_free_disk_mb),
           "free space: `du -sh " + e.log_dir + "/*`; old runs can be archived and removed");
  } else {
    r.item(Verdict::kPass, fmt::format("logs: {:.0f} MiB free under {}", free_mb, e.log_dir));
  }
}

int run_doctor(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    fmt::print(stderr, "{}: cannot read the deployment file\n", file);
    return 2;
  } catch (const YAML::Exception& failure) {
    fmt::print(stderr, "{}:{}: {}\n", file, failure.mark.line + 1, failure.msg);
    return 2;
  }
  VehicleIoSettings io;
  std::string error;
  if (!hitch::vehicle_io::parse_vehicle_io_settings(root["io"], io, error)) {
    fmt::print(stderr, "{}: {}\n", file, error);
    return 2;
  }
  Expectations e;
  if (!read_expectations(file, root, e, error)) {
    fmt::print(stderr, "{}\n", error);
    return 2;
  }
  if (fs::path(e.dbc_path).is_relative() && !fs::exists(e.dbc_path)) {
    if (const char* source = std::getenv("HITCH_SOURCE_DIR")) e.dbc_path = (fs::path(source) / e.dbc_path).string();
  }
  fmt::print("hitch doctor: {}\n", file);
  Report report;
  check_can(io, e, report);
  check_receiver("tractor", io.gps.tractor, e, report);
  check_receiver("trailer", io.gps.trailer, e, report);
  check_realtime(e, report);
  check_dds_and_disk(e, report);
  fmt::print("{} passed, {} warnings, {} failed: {}\n", report.passed, report.warned, report.failed,
             report.failed == 0 ? "ready to engage" : "not ready to engage");
  return report.failed == 0 ? 0 : 1;
}

const bool registered = hitch::cli::register_command(
    "doctor", "Pre-flight check of a vehicle against its deployment file (CAN, receivers, real time, DDS, disk)",
    [](CLI::App& sub) {
      auto file = std::make_shared<std::string>();
      sub.add_option("--deployment", *file, "the vehicle's deployment file (deployments/vehicle/vehicle.yaml)")->required();
      sub.callback([file] { hitch::cli::set_exit_code(run_doctor(*file)); });
    });

}  // namespace
