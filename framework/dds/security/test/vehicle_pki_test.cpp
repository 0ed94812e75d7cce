// hitch security's CAs and documents, and the checks a process makes of its identity
// directory before it opens a participant. Every failure must name the file at fault.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>

#include "framework/dds/security/cyclone_security_config.hpp"
#include "framework/dds/security/identity.hpp"
#include "framework/dds/security/openssl_cli.hpp"
#include "framework/dds/security/vehicle_pki.hpp"

namespace hitch::dds::security {
namespace {

using ::testing::HasSubstr;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::trunc) << text; }

class VehiclePkiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = "/tmp/hitch-pki-test-" + std::to_string(::getpid());
    ::mkdir(root_.c_str(), 0700);
    InitOptions options;
    options.vehicle = "tractor-7";
    std::string error;
    ASSERT_TRUE(init_vehicle(root_ + "/vehicle", options, error)) << error;
  }
  static void TearDownTestSuite() { std::system(("rm -rf " + root_).c_str()); }

  // A copy of one identity directory that a test may damage.
  std::string copy_of(const std::string& identity) {
    const std::string dir = root_ + "/copy-" + identity + "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::system(("rm -rf " + dir + " && cp -r " + root_ + "/vehicle/" + identity + " " + dir).c_str());
    return dir;
  }

  static std::string root_;
};
std::string VehiclePkiTest::root_;

TEST_F(VehiclePkiTest, EveryProcessRoleGetsAVerifiableIdentityNamedByItsSubject) {
  for (const std::string& role : process_roles()) {
    std::string error;
    const auto identity = verify_identity(root_ + "/vehicle/" + role, error);
    ASSERT_TRUE(identity) << role << ": " << error;
    EXPECT_EQ(identity->subject, "CN=" + role + ",OU=process,O=tractor-7");
  }
}

TEST_F(VehiclePkiTest, LeastPrivilegeOnlyTheGraphWritesControlCommandEachSupervisorItsStatusAndMonitorWritesNothing) {
  const std::string graph = read(root_ + "/vehicle/graph/permissions.xml");
  const std::string standby = read(root_ + "/vehicle/standby/permissions.xml");
  const std::string monitor = read(root_ + "/vehicle/monitor/permissions.xml");
  const auto publish_block = [](const std::string& xml) {
    const auto start = xml.find("<publish>");
    return start == std::string::npos ? std::string() : xml.substr(start, xml.find("</publish>") - start);
  };
  EXPECT_THAT(publish_block(graph), HasSubstr("<topic>hitch_control_command</topic>"));
  EXPECT_THAT(publish_block(standby), Not(HasSubstr("hitch_control_command")));
  EXPECT_THAT(publish_block(standby), Not(HasSubstr("hitch_operator_command")));
  // Each supervisor writes its own status topic only.
  EXPECT_THAT(publish_block(graph), HasSubstr("<topic>hitch_supervisor_status</topic>"));
  EXPECT_THAT(publish_block(graph), Not(HasSubstr("hitch_standby_status")));
  EXPECT_THAT(publish_block(standby), HasSubstr("<topic>hitch_standby_status</topic>"));
  EXPECT_THAT(publish_block(standby), Not(HasSubstr("hitch_supervisor_status")));
  EXPECT_THAT(monitor, HasSubstr("<topic>hitch_standby_status</topic>"));
  EXPECT_EQ(publish_block(monitor), "");
  EXPECT_THAT(graph, HasSubstr("<subject_name>CN=graph,OU=process,O=tractor-7</subject_name>"));
  // Every grant is for the deployment's partition only.
  EXPECT_THAT(graph, HasSubstr("<partitions><partition>hitch</partition></partitions>"));
  EXPECT_THAT(graph, Not(HasSubstr("<partition>*</partition>")));
}

TEST_F(VehiclePkiTest, InitRefusesADirectoryThatAlreadyHoldsAVehicle) {
  InitOptions options;
  options.vehicle = "tractor-7";
  std::string error;
  EXPECT_FALSE(init_vehicle(root_ + "/vehicle", options, error));
  EXPECT_THAT(error, HasSubstr("already holds"));
  options.vehicle = "Bad Name";
  EXPECT_FALSE(init_vehicle(root_ + "/other", options, error));
  EXPECT_THAT(error, HasSubstr("--vehicle"));
  options.vehicle = "tractor-8";
  options.partition = "hitch*";
  EXPECT_FALSE(init_vehicle(root_ + "/other", options, error));
  EXPECT_THAT(error, HasSubstr("--partition 'hitch*'"));
}

TEST_F(VehiclePkiTest, OperatorIsAPersonWithItsOwnSubjectAndValidity) {
  std::string error;
  const std::time_t now = std::time(nullptr);
  ASSERT_TRUE(add_operator(root_ + "/vehicle", "alice", now - 60, now + 86400, error)) << error;
  const auto identity = verify_identity(operator_directory(root_ + "/vehicle", "alice"), error);
  ASSERT_TRUE(identity) << error;
  EXPECT_EQ(identity->subject, "CN=alice,OU=operator,O=tractor-7");
  const std::string permissions = read(operator_directory(root_ + "/vehicle", "alice") + "/permissions.xml");
  EXPECT_THAT(permissions, HasSubstr("<topic>hitch_operator_command</topic>"));
  // Its own partition, which no other grant names: what a reader learns the operator from.
  EXPECT_THAT(permissions, HasSubstr("<partition>hitch</partition><partition>hitch.operator.alice</partition>"));
  EXPECT_FALSE(add_operator(root_ + "/vehicle", "alice", now - 60, now + 86400, error));
  EXPECT_THAT(error, HasSubstr("already exists"));
}

TEST_F(VehiclePkiTest, ExpiredOperatorIsRefusedNamingItsCertificateAndSubject) {
  std::string error;
  const std::time_t now = std::time(nullptr);
  ASSERT_TRUE(add_operator(root_ + "/vehicle", "bob", now - 3 * 86400, now - 86400, error)) << error;
  EXPECT_FALSE(verify_identity(operator_directory(root_ + "/vehicle", "bob"), error));
  EXPECT_THAT(error, HasSubstr("operator-bob/cert.pem: certificate has expired"));
  EXPECT_THAT(error, HasSubstr("CN=bob,OU=operator,O=tractor-7"));
}

TEST_F(VehiclePkiTest, RevokedOperatorIsOnTheRevocationListEveryIdentityCarries) {
  std::string error;
  const std::time_t now = std::time(nullptr);
  ASSERT_TRUE(add_operator(root_ + "/vehicle", "carol", now - 60, now + 86400, error)) << error;
  const std::string kept = copy_of("operator-carol");  // what carol still holds after the revocation
  ASSERT_TRUE(revoke_identity(root_ + "/vehicle", "carol", error)) << error;
  EXPECT_FALSE(verify_identity(operator_directory(root_ + "/vehicle", "carol"), error));
  EXPECT_THAT(error, HasSubstr("certificate revoked"));
  EXPECT_THAT(read(operator_directory(root_ + "/vehicle", "carol") + "/permissions.xml"), HasSubstr("<deny_rule>"));
  // The vehicle's own identities carry the new list and still verify.
  EXPECT_TRUE(verify_identity(root_ + "/vehicle/graph", error)) << error;
  EXPECT_EQ(read(root_ + "/vehicle/graph/crl.pem"), read(root_ + "/vehicle/ca/crl.pem"));
  // carol's old directory verifies against its old list: only the vehicle's list stops her.
  EXPECT_TRUE(verify_identity(kept, error)) << error;
  EXPECT_FALSE(revoke_identity(root_ + "/vehicle", "nobody", error));
  EXPECT_THAT(error, HasSubstr("no operator or process identity"));
}

TEST_F(VehiclePkiTest, PermissionsWhoseSignatureDoesNotVerifyAreRefusedNamingTheFile) {
  const std::string dir = copy_of("monitor");
  std::string text = read(dir + "/permissions.p7s");
  const auto at = text.find("hitch_vehicle_state");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 19, "hitch_control_comma");  // a monitor granting itself another topic
  write(dir + "/permissions.p7s", text);
  std::string error;
  EXPECT_FALSE(verify_identity(dir, error));
  EXPECT_THAT(error, HasSubstr(dir + "/permissions.p7s: signature does not verify"));
}

TEST_F(VehiclePkiTest, GovernanceSignedByAnotherKeyIsRefusedNamingTheFile) {
  const std::string dir = copy_of("graph");
  std::string error;
  ASSERT_TRUE(run_openssl({"req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
                           dir + "/other.key", "-out", dir + "/other.pem", "-days", "1", "-subj", "/CN=other"},
                          error))
      << error;
  ASSERT_TRUE(run_openssl({"smime", "-sign", "-text", "-in", root_ + "/vehicle/ca/governance.xml", "-out",
                           dir + "/governance.p7s", "-signer", dir + "/other.pem", "-inkey", dir + "/other.key"},
                          error))
      << error;
  EXPECT_FALSE(verify_identity(dir, error));
  EXPECT_THAT(error, HasSubstr(dir + "/governance.p7s: signature does not verify against the permissions CA"));
}

TEST_F(VehiclePkiTest, MalformedGovernanceSignedByThePermissionsCaIsRefusedWithItsLine) {
  const std::string dir = copy_of("graph");
  write(dir + "/bad.xml", "<?xml version=\"1.0\"?>\n<dds>\n  <domain_access_rules>\n</dds>\n");
  std::string error;
  ASSERT_TRUE(run_openssl({"smime", "-sign", "-text", "-in", dir + "/bad.xml", "-out", dir + "/governance.p7s", "-signer",
                           root_ + "/vehicle/ca/permissions_ca.pem", "-inkey", root_ + "/vehicle/ca/permissions_ca.key"},
                          error))
      << error;
  EXPECT_FALSE(verify_identity(dir, error));
  EXPECT_THAT(error, HasSubstr(dir + "/governance.p7s:4: malformed XML"));
}

TEST_F(VehiclePkiTest, PrivateKeyOfAnotherIdentityIsRefusedNamingTheKeyFile) {
  const std::string dir = copy_of("graph");
  write(dir + "/key.pem", read(root_ + "/vehicle/monitor/key.pem"));
  std::string error;
  EXPECT_FALSE(verify_identity(dir, error));
  EXPECT_THAT(error, HasSubstr(dir + "/key.pem: private key does not match the certificate"));
}

TEST_F(VehiclePkiTest, CertificateFromAnotherIdentityCaIsRefused) {
  const std::string dir = copy_of("graph");
  write(dir + "/identity_ca.pem", read(root_ + "/vehicle/ca/permissions_ca.pem"));
  std::string error;
  EXPECT_FALSE(verify_identity(dir, error));
  EXPECT_THAT(error, HasSubstr(dir + "/cert.pem: unable to get local issuer certificate"));
}

TEST_F(VehiclePkiTest, MissingFileAndSubjectThePermissionsDoNotNameAreRefused) {
  const std::string dir = copy_of("graph");
  std::remove((dir + "/cert.pem").c_str());
  std::string error;
  EXPECT_FALSE(verify_identity(dir, error));
  EXPECT_THAT(error, HasSubstr(dir + "/cert.pem: No such file"));
  // The monitor's certificate and key with the graph's permissions: no grant names it.
  write(dir + "/cert.pem", read(root_ + "/vehicle/monitor/cert.pem"));
  write(dir + "/key.pem", read(root_ + "/vehicle/monitor/key.pem"));
  EXPECT_FALSE(verify_identity(dir, error));
  EXPECT_THAT(error, HasSubstr(dir + "/permissions.p7s: no grant names the subject CN=monitor,OU=process,O=tractor-7"));
  EXPECT_FALSE(verify_identity(root_ + "/no-such-dir", error));
  EXPECT_THAT(error, HasSubstr("no such identity directory"));
}

TEST(CycloneSecurityConfigTest, SecurityElementGoesInsideTheDomainWithEveryFileAsAUri) {
  const IdentityFiles files = identity_files("/v/graph");
  const auto config = with_security("<CycloneDDS><Domain Id=\"any\"><General/></Domain></CycloneDDS>", files);
  ASSERT_TRUE(config);
  EXPECT_THAT(*config, HasSubstr("<General/>    <Security>"));
  EXPECT_THAT(*config, HasSubstr("<IdentityCertificate>file:/v/graph/cert.pem</IdentityCertificate>"));
  EXPECT_THAT(*config, HasSubstr("<Permissions>file:/v/graph/permissions.p7s</Permissions>"));
  EXPECT_THAT(*config, HasSubstr("</Security>\n  </Domain>"));
  EXPECT_FALSE(with_security(*config, files));  // never two
  EXPECT_FALSE(with_security("<CycloneDDS/>", files));
}

}  // namespace
}  // namespace hitch::dds::security
