// `hitch doctor --deployment FILE` as the vehicle engineer runs it: against this machine (no
// AF_CAN), receivers that are pseudo-terminals streaming NMEA, garbage or nothing, and bad
// deployment files. Each case runs the real binary and reads its output and exit status.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <thread>

#include "components/gps/test/nmea_test_support.hpp"
#include "components/gps/test/pseudo_terminal.hpp"
#include "framework/can/socketcan_transport.hpp"

namespace {

namespace fs = std::filesystem;
using hitch::gps::test::PseudoTerminal;

struct DoctorRun {
  int exit_code = -1;
  std::string output;
  double seconds = 0.0;
};

DoctorRun run_doctor(const fs::path& deployment) {
  const auto start = std::chrono::steady_clock::now();
  DoctorRun run;
  const std::string command = std::string(HITCH_BINARY) + " doctor --deployment " + deployment.string() + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) run.output.append(buffer, n);
  const int status = ::pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

// Writes receiver output into a pseudo-terminal until stopped: NMEA at 20 Hz (GGA and GST, or
// a receiver configured for GNS instead of GGA), or garbage.
class Receiver {
 public:
  enum class Talk { kRtkAt20Hz, kGnsRtkAt20Hz, kGnsUnderARoof, kGarbage, kNothing };
  explicit Receiver(Talk talk) : talk_(talk), thread_([this] { run(); }) {}
  ~Receiver() {
    stop_ = true;
    thread_.join();
  }
  const std::string& path() const { return pty_.slave_path(); }

 private:
  void run() {
    std::mt19937 random(7);
    while (!stop_) {
      if (talk_ == Talk::kRtkAt20Hz) {
        pty_.write(hitch::gps::test::with_checksum(
                       "GNGGA,123519.00,4807.03812345,N,01131.00012345,E,4,24,0.62,545.412,M,46.900,M,1.0,0001") +
                   "\r\n" + hitch::gps::test::with_checksum("GNGST,123519.00,0.012,0.008,0.006,45.2,0.007,0.006,0.014") +
                   "\r\n");
      } else if (talk_ == Talk::kGnsRtkAt20Hz || talk_ == Talk::kGnsUnderARoof) {
        // With its sky once a second: GPS on two signals, GLONASS.
        pty_.write(hitch::gps::test::with_checksum(
                       "GNGNS,123519.00,4807.03812345,N,01131.00012345,E,RRR,24,0.62,545.412,46.900,1.0,0001,S") +
                   "\r\n" + hitch::gps::test::with_checksum("GNGST,123519.00,0.012,0.008,0.006,45.2,0.007,0.006,0.014") +
                   "\r\n");
        if (++epoch_ % 20 == 1 && talk_ == Talk::kGnsUnderARoof) {
          pty_.write(hitch::gps::test::with_checksum("GPGSV,1,1,04,01,25,070,21,07,13,130,,13,48,243,,14,66,049,18") + "\r\n");
        } else if (epoch_ % 20 == 1) {
          pty_.write(hitch::gps::test::with_checksum("GPGSV,2,1,05,01,25,070,31,07,13,130,23,13,48,243,,14,66,049,33,1") +
                     "\r\n" + hitch::gps::test::with_checksum("GPGSV,2,2,05,15,32,280,35,1") + "\r\n" +
                     hitch::gps::test::with_checksum("GPGSV,1,1,02,01,25,070,37,07,13,130,18,6") + "\r\n" +
                     hitch::gps::test::with_checksum("GLGSV,1,1,02,69,14,237,19,78,30,090,41,1") + "\r\n");
        }
      } else if (talk_ == Talk::kGarbage) {
        // What 115200 baud reads of a receiver that talks at 38400: bytes, no '$' lines.
        std::string noise(64, '\0');
        for (char& c : noise) c = static_cast<char>(0x80 | (random() & 0x7F));
        pty_.write(noise);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  PseudoTerminal pty_;
  Talk talk_;
  int epoch_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class DoctorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hitch-doctor-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    const char* source = std::getenv("HITCH_SOURCE_DIR");
    dbc_ = fs::path(source ? source : ".") / "schemas" / "hitch.dbc";
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path deployment(const std::string& tractor, const std::string& trailer, const std::string& can = "can0",
                      const std::string& extra_can = "", const std::string& extra = "",
                      const std::string& sentences = "GGA, GST") {
    const fs::path file = dir_ / "vehicle.yaml";
    std::ofstream(file) << "realtime: {fifo_priority: 80, cpu: -1, lock_memory: true}\n"
                        << "io:\n  gps:\n    tractor: " << tractor << "\n    trailer: " << trailer
                        << "\n    baud: 115200\n    rate_hz: 20\n    sentences: [" << sentences << "]\n"
                        << "    datum: {lat_deg: 50.864, lon_deg: 4.679, height_m: 60}\n"
                        << "  can: {backend: socketcan, interface: " << can << extra_can << "}\n"
                        << "preflight: {dbc: " << dbc_.string() << ", listen_s: 1, log_dir: " << dir_.string()
                        << ", min_free_disk_mb: 1}\n"
                        << extra;
    return file;
  }

  fs::path dir_;
  fs::path dbc_;
};

TEST_F(DoctorTest, ThisMachinesMissingAfCanIsAFailureWithTheReason) {
  if (hitch::can::socketcan_available()) GTEST_SKIP() << "this kernel has AF_CAN";
  Receiver tractor(Receiver::Talk::kRtkAt20Hz), trailer(Receiver::Talk::kRtkAt20Hz);
  const DoctorRun run = run_doctor(deployment(tractor.path(), trailer.path()));
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("FAIL  can: this kernel has no AF_CAN support"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("fix: modprobe can-raw"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("not ready to engage"), std::string::npos) << run.output;
}

TEST_F(DoctorTest, StreamingRtkReceiversPassEveryReceiverItem) {
  Receiver tractor(Receiver::Talk::kRtkAt20Hz), trailer(Receiver::Talk::kRtkAt20Hz);
  const DoctorRun run = run_doctor(deployment(tractor.path(), trailer.path()));
  for (const char* which : {"tractor", "trailer"}) {
    const std::string prefix = std::string("PASS  gps ") + which + " ";
    EXPECT_NE(run.output.find(prefix), std::string::npos) << run.output;
    EXPECT_NE(run.output.find(": opened exclusively at 115200 baud"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find(": streams GGA, GST"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find(": RTK fixed"), std::string::npos) << run.output;
  }
  EXPECT_EQ(run.output.find("FAIL  gps"), std::string::npos) << run.output;
}

TEST_F(DoctorTest, ReceiversSendingGnsInsteadOfGgaPassEveryReceiverItem) {
  Receiver tractor(Receiver::Talk::kGnsRtkAt20Hz), trailer(Receiver::Talk::kGnsRtkAt20Hz);
  const DoctorRun run = run_doctor(deployment(tractor.path(), trailer.path(), "can0", "", "", "GNS, GST"));
  for (const auto& [which, path] : {std::pair{"tractor", tractor.path()}, std::pair{"trailer", trailer.path()}}) {
    const std::string prefix = std::string("PASS  gps ") + which + " " + path;
    EXPECT_NE(run.output.find(prefix + ": streams GNS, GST"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find(prefix + ": RTK fixed"), std::string::npos) << run.output;
  }
  EXPECT_NE(run.output.find(": fixes (GGA/GNS) at "), std::string::npos) << run.output;
  // Its sky from GSV: GPS 01 on two signals counted once with its best SNR (37).
  EXPECT_NE(run.output.find(": sky GPS 5 (4 with signal, SNR mean 32, max 37 dB-Hz), GLONASS 2 (2 with signal, SNR mean 30, "
                            "max 41 dB-Hz)"),
            std::string::npos)
      << run.output;
  EXPECT_EQ(run.output.find("FAIL  gps"), std::string::npos) << run.output;
}

TEST_F(DoctorTest, AReceiverUnderARoofIsAWarningWithItsSky) {
  Receiver tractor(Receiver::Talk::kGnsUnderARoof), trailer(Receiver::Talk::kGnsRtkAt20Hz);
  const DoctorRun run = run_doctor(deployment(tractor.path(), trailer.path(), "can0", "", "", "GNS, GST"));
  EXPECT_NE(run.output.find("WARN  gps tractor " + tractor.path() +
                            ": sky GPS 4 (2 with signal, SNR mean 20, max 21 dB-Hz): 2 satellites with a signal, RTK needs 5"),
            std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("fix: give the antenna an open sky"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("PASS  gps trailer " + trailer.path() + ": sky GPS 5"), std::string::npos) << run.output;
}

TEST_F(DoctorTest, AReceiverThatTalksAtAnotherBaudIsAFailureNamingTheDevice) {
  Receiver tractor(Receiver::Talk::kGarbage), trailer(Receiver::Talk::kRtkAt20Hz);
  const DoctorRun run = run_doctor(deployment(tractor.path(), trailer.path()));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("FAIL  gps tractor " + tractor.path() + ": "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("the receiver talks at another baud"), std::string::npos) << run.output;
}

TEST_F(DoctorTest, ASilentReceiverFailsWithinTheListenTimeAndNeverHangs) {
  Receiver tractor(Receiver::Talk::kNothing), trailer(Receiver::Talk::kNothing);
  const DoctorRun run = run_doctor(deployment(tractor.path(), trailer.path()));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("gps tractor " + tractor.path() + ": silent for 1 s"), std::string::npos) << run.output;
  EXPECT_LT(run.seconds, 10.0);
}

TEST_F(DoctorTest, ADirectoryAsTheReceiverIsAFailureNamingIt) {
  Receiver trailer(Receiver::Talk::kRtkAt20Hz);
  const DoctorRun run = run_doctor(deployment(dir_.string(), trailer.path()));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("FAIL  gps tractor " + dir_.string() + ": is a directory, not a serial device"),
            std::string::npos)
      << run.output;
}

TEST_F(DoctorTest, AMissingInterfaceAndABitrateTheDbcDoesNotMatchAreFailures) {
  Receiver tractor(Receiver::Talk::kRtkAt20Hz), trailer(Receiver::Talk::kRtkAt20Hz);
  const DoctorRun run = run_doctor(deployment(tractor.path(), trailer.path(), "nosuchcan9", ", bitrate: 250000"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("FAIL  can: no interface nosuchcan9"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("FAIL  can: io.can.bitrate 250000 but the DBC"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("says 500000"), std::string::npos) << run.output;
}

TEST_F(DoctorTest, AMissingDdsSecurityIdentityIsAFailureNamingTheFile) {
  Receiver tractor(Receiver::Talk::kRtkAt20Hz), trailer(Receiver::Talk::kRtkAt20Hz);
  const fs::path security = dir_ / "security";
  fs::create_directories(security / "graph");
  const DoctorRun run = run_doctor(
      deployment(tractor.path(), trailer.path(), "can0", "", "dds: {domain_id: 0, security_dir: " + security.string() + "}\n"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("FAIL  dds security: " + (security / "graph").string()), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("fix: hitch security init"), std::string::npos) << run.output;
}

TEST_F(DoctorTest, ADeploymentItCannotReadExitsTwoWithFileLineAndKey) {
  const fs::path file = dir_ / "bad.yaml";
  std::ofstream(file) << "io:\n  gps:\n    tractor: /dev/a\n    trailer: /dev/b\n    datum: {lat_deg: 0, lon_deg: 0, height_m: 0}\n"
                      << "  can: {backend: carrier-pigeon}\n";
  const DoctorRun run = run_doctor(file);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find(file.string() + ": line 6: io.can.backend: 'carrier-pigeon' is neither socketcan nor userspace"),
            std::string::npos)
      << run.output;
}

}  // namespace
