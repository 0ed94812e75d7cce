#pragma once
// What the distributed tests share: the single-process reference run, and a deployment of
// their own domain and partition (ctest runs tests in parallel).
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/distributed/paper_loop.hpp"
#include "contracts/path/paper_path.hpp"
#include "framework/dds/security/vehicle_pki.hpp"

namespace hitch::distributed::test {

// The first 30 m are straight and driven with (nearly) zero steering; the first arc starts
// about 153 samples in at 1 m/s (mu 0.9) and its preview 15 samples earlier. 200 samples
// compare the two variants where both controllers steer hard.
inline constexpr std::uint32_t kComparedSamples = 200;

inline bool steers_into_the_first_arc(const std::vector<LoopSample>& samples) {
  double tractor_max = 0.0;
  double trailer_max = 0.0;
  for (const LoopSample& s : samples) {
    tractor_max = std::max(tractor_max, std::abs(s.tractor_rad));
    trailer_max = std::max(trailer_max, std::abs(s.trailer_rad));
  }
  return tractor_max > 0.05 && trailer_max > 0.01;
}

// The single-process cooperative set on the paper path: the steering every variant must repeat.
inline std::vector<LoopSample> single_process_run(const reference::Path& path, const LoopOptions& options,
                                                  std::uint32_t samples) {
  std::string error;
  auto set = control_stack::ControllerSet::create(control_stack::ControllerSetKind::kCooperative, options.nmpc, error);
  SingleProcessSet single(std::move(set));
  std::string loop_error;
  const auto loop = PaperLoop::create(path, options, loop_error);
  if (!loop) {
    ADD_FAILURE() << loop_error;
    return {};
  }
  std::vector<LoopSample> out;
  run_samples(*loop, single, samples, 0, out);
  return out;
}

struct Deployment {
  std::string dir;
  std::string path;
  std::string security_dir;  // empty with security off
};

// The same tests with DDS Security on (ctest's *.security_on): the tractor (this process) and
// the trailer process each open with their identity, from a vehicle made for the test's
// partition as `hitch security init` makes one, on the topics its permissions grant.
inline bool security_on() {
  const char* on = std::getenv("HITCH_TEST_DDS_SECURITY");
  return on != nullptr && on[0] == '1';
}

inline Deployment make_deployment(const std::string& name) {
  const std::string id = std::to_string(::getpid());
  Deployment d;
  d.dir = "/tmp/hitch-distributed-" + name + "-" + id;
  ::mkdir(d.dir.c_str(), 0700);
  d.path = d.dir + "/deployment.yaml";
  const std::string partition = "test-distributed-" + name + "-" + id;
  const std::string topics = security_on() ? "hitch" : "test";
  if (security_on()) {
    d.security_dir = d.dir + "/security";
    std::filesystem::remove_all(d.security_dir);
    dds::security::InitOptions options;
    options.vehicle = "test-vehicle";
    options.partition = partition;
    std::string error;
    if (!dds::security::init_vehicle(d.security_dir, options, error)) {
      std::fprintf(stderr, "make_deployment: the test vehicle's security: %s\n", error.c_str());
      std::abort();  // no test may run with security half set up
    }
  }
  std::ofstream out(d.path);
  out << "dds:\n"
      << "  domain_id: " << 1 + ::getpid() % 200 << "\n"
      << "  partition: " << partition << "\n"
      << (d.security_dir.empty() ? std::string() : "  security_dir: " + d.security_dir + "\n")
      << "  qos:\n"
      << "    plan: {reliability: reliable, depth: 4}\n"
      << "  publish:\n"
      << "    - {port: distributed.request, topic: " << topics << "_distributed_request, qos: plan}\n"
      << "    - {port: distributed.trailer_plan, topic: " << topics << "_distributed_trailer_plan, qos: plan}\n";
  return d;
}

inline void remove_deployment(const Deployment& d) {
  ::unlink(d.path.c_str());
  if (!d.security_dir.empty()) std::filesystem::remove_all(d.security_dir);
  ::rmdir(d.dir.c_str());
}

}  // namespace hitch::distributed::test
