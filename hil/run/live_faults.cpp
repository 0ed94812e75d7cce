#include "hil/run/live_faults.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "hil/scenario/scenario.hpp"

namespace hitch::hil {
namespace {

namespace fs = std::filesystem;

constexpr const char* kInboxDir = "inject";
constexpr const char* kFaultSuffix = ".fault";

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool write_atomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) return false;
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  return !ec;
}

// The fault's fields as written to the inbox: one line "kind=..." then one key=value a line.
std::string fault_file_text(const std::string& kind, const std::vector<std::string>& fields) {
  std::string text = "kind=" + kind + "\n";
  for (const auto& f : fields) text += f + "\n";
  return text;
}

}  // namespace

std::optional<FaultSpec> parse_live_fault(const std::string& kind, const std::vector<std::string>& fields,
                                          std::string& error) {
  // The scenario loader is the one validator of faults: the fields go into a minimal scenario
  // as its only fault's YAML flow, and its errors come back with the fault's key.
  std::string flow = "kind: " + kind + ", at_s: 0";
  if (kind.find_first_of(",{}[]:#\"'\n ") != std::string::npos || kind.empty()) {
    error = "kind: '" + kind + "' is not a fault kind";
    return std::nullopt;
  }
  for (const auto& field : fields) {
    const auto eq = field.find('=');
    if (eq == std::string::npos || eq == 0) {
      error = "'" + field + "': expected key=value";
      return std::nullopt;
    }
    const std::string key = field.substr(0, eq);
    const std::string value = field.substr(eq + 1);
    if (key == "at_s" || key == "kind") {
      error = key + ": set by the HIL (the fault starts when it is injected)";
      return std::nullopt;
    }
    if ((key + value).find_first_of(",{}[]:#\"'\n") != std::string::npos || value.empty()) {
      error = key + ": '" + value + "' is not a plain value";
      return std::nullopt;
    }
    flow += ", " + key + ": " + value;
  }
  const std::string text = "name: live-fault\npath:\n  segments:\n    - line: {length_m: 10}\nfaults:\n  - {" + flow + "}\n";
  const ScenarioLoad load = load_scenario_text(text, "inject");
  if (!load.ok() || load.scenario->faults.size() != 1) {
    if (load.errors.empty()) {
      error = "not a fault";
    } else {
      const auto& e = load.errors.front();
      std::string key = e.key;
      if (key.rfind("faults[0].", 0) == 0) key = key.substr(10);
      error = key + ": " + e.message;
    }
    return std::nullopt;
  }
  FaultSpec fault = load.scenario->faults.front();
  fault.line = 0;
  return fault;
}

InjectOutcome inject_live_fault(const std::string& out_dir, const std::string& kind,
                                const std::vector<std::string>& fields, double timeout_s) {
  InjectOutcome outcome;
  std::string error;
  if (!parse_live_fault(kind, fields, error)) {
    outcome.exit_code = 2;
    outcome.message = error;
    return outcome;
  }
  const fs::path inbox = fs::path(out_dir) / kInboxDir;
  if (!fs::is_directory(inbox)) {
    outcome.message = "no real-time HIL runs on " + out_dir + " (no " + inbox.string() +
                      "; start it with hitch hil run --realtime --out " + out_dir + ")";
    return outcome;
  }
  const auto now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch()).count();
  const std::string name = std::to_string(now_ns) + "-" + std::to_string(::getpid());
  const fs::path file = inbox / (name + kFaultSuffix);
  if (!write_atomically(file, fault_file_text(kind, fields))) {
    outcome.message = "cannot write " + file.string();
    return outcome;
  }
  const fs::path accepted = inbox / (name + ".accepted");
  const fs::path refused = inbox / (name + ".refused");
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < give_up) {
    std::error_code ec;
    if (fs::exists(accepted, ec)) {
      outcome.exit_code = 0;
      outcome.message = read_text(accepted);
      fs::remove(accepted, ec);
      return outcome;
    }
    if (fs::exists(refused, ec)) {
      outcome.exit_code = 2;
      outcome.message = read_text(refused);
      fs::remove(refused, ec);
      return outcome;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::error_code ec;
  fs::remove(file, ec);
  outcome.message = "the HIL on " + out_dir + " did not take the fault within " + std::to_string(timeout_s) +
                    " s (has the run ended?)";
  return outcome;
}

LiveFaultInbox::LiveFaultInbox(std::string out_dir) : dir_((fs::path(out_dir) / kInboxDir).string()) {
  std::error_code ec;
  fs::remove_all(dir_, ec);
  fs::create_directories(dir_, ec);
}

LiveFaultInbox::~LiveFaultInbox() {
  std::error_code ec;  // best effort: nothing in it means anything once the run ended
  fs::remove_all(dir_, ec);
}

std::size_t LiveFaultInbox::take(double t_s, const std::function<std::string(const FaultSpec&)>& add) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    if (entry.path().extension() == kFaultSuffix) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::size_t added = 0;
  for (const auto& file : files) {
    std::istringstream lines(read_text(file));
    std::string line;
    std::string kind;
    std::vector<std::string> fields;
    while (std::getline(lines, line)) {
      if (line.rfind("kind=", 0) == 0) {
        kind = line.substr(5);
      } else if (!line.empty()) {
        fields.push_back(line);
      }
    }
    std::string error;
    auto fault = parse_live_fault(kind, fields, error);
    if (fault) {
      fault->at_s = t_s;
      error = add(*fault);
    }
    const std::string stem = file.stem().string();
    if (fault && error.empty()) {
      ++added;
      write_atomically(fs::path(dir_) / (stem + ".accepted"),
                       "injected " + to_yaml_flow(*fault) + " at t = " + std::to_string(t_s) + " s\n");
    } else {
      write_atomically(fs::path(dir_) / (stem + ".refused"), error + "\n");
    }
    fs::remove(file, ec);
  }
  return added;
}

}  // namespace hitch::hil
