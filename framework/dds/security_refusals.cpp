#include "framework/dds/security_refusals.hpp"

#include <dds/dds.h>

#include <cstdio>
#include <mutex>
#include <set>
#include <utility>

namespace hitch::dds {

namespace {

std::mutex g_mutex;
std::vector<SecurityRefusal> g_pending;
std::set<std::pair<std::string, std::string>> g_seen;

// "/O=a/OU=b/CN=c" (OpenSSL's one-line form) as the permissions write it: "CN=c,OU=b,O=a".
std::string subject_from_oneline(const std::string& oneline) {
  std::vector<std::string> parts;
  std::size_t at = 0;
  while (at < oneline.size()) {
    const std::size_t next = oneline.find('/', at + 1);
    const std::string part = oneline.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1);
    if (!part.empty()) parts.push_back(part);
    if (next == std::string::npos) break;
    at = next;
  }
  std::string subject;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) subject += (subject.empty() ? "" : ",") + *it;
  return subject;
}

void on_log(void*, const dds_log_data_t* data) {
  std::fwrite(data->message, 1, data->size, stderr);
  if (data->size == 0 || data->message[data->size - 1] != '\n') std::fputc('\n', stderr);
  SecurityRefusal refusal;
  if (!SecurityRefusals::parse(std::string(data->message, data->size), refusal)) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_seen.insert({refusal.subject, refusal.reason}).second) g_pending.push_back(std::move(refusal));
}

}  // namespace

bool SecurityRefusals::parse(const std::string& line, SecurityRefusal& out) {
  const std::string marker = "error: ";
  const std::string subject_marker = "; subject: ";
  const auto error_at = line.find(marker);
  const auto subject_at = line.find(subject_marker);
  if (line.find("handshake") == std::string::npos || error_at == std::string::npos || subject_at == std::string::npos ||
      subject_at < error_at) {
    return false;
  }
  out.reason = line.substr(error_at + marker.size(), subject_at - error_at - marker.size());
  std::string oneline = line.substr(subject_at + subject_marker.size());
  const auto end = oneline.find_first_of("(\n");
  if (end != std::string::npos) oneline.resize(end);
  out.subject = subject_from_oneline(oneline);
  return !out.subject.empty();
}

void SecurityRefusals::watch() {
  static std::once_flag once;
  std::call_once(once, [] { dds_set_log_sink(on_log, nullptr); });
}

std::vector<SecurityRefusal> SecurityRefusals::take() {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::vector<SecurityRefusal> out;
  out.swap(g_pending);
  return out;
}

}  // namespace hitch::dds
