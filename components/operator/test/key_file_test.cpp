#include "components/operator/key_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace hitch::operator_io {
namespace {

class KeyFileTest : public ::testing::Test {
 protected:
  void SetUp() override { path_ = "/tmp/hitch-key-test-" + std::to_string(::getpid()) + ".key"; }
  void TearDown() override { std::remove(path_.c_str()); }
  void write(const std::string& text, mode_t mode) {
    std::ofstream(path_) << text;
    ::chmod(path_.c_str(), mode);
  }
  std::string path_;
  const std::string hex64_ = std::string(64, 'a');
};

TEST_F(KeyFileTest, LoadsOwnerOnlyHexKey) {
  write(hex64_ + "\n", 0600);
  CommandKey key;
  std::string error;
  ASSERT_TRUE(load_key_file(path_, key, error)) << error;
  ASSERT_EQ(key.bytes.size(), 32u);
  EXPECT_EQ(key.bytes[0], 0xAA);
}

TEST_F(KeyFileTest, RefusesGroupReadableKey) {
  write(hex64_, 0640);
  CommandKey key;
  std::string error;
  EXPECT_FALSE(load_key_file(path_, key, error));
  EXPECT_EQ(error, "key file " + path_ + ": readable by group or others (mode 0640); chmod 600 " + path_);
}

TEST_F(KeyFileTest, RefusesWorldReadableKey) {
  write(hex64_, 0604);
  CommandKey key;
  std::string error;
  EXPECT_FALSE(load_key_file(path_, key, error));
  EXPECT_NE(error.find("mode 0604"), std::string::npos);
}

TEST_F(KeyFileTest, RefusesKeyShorterThan32Bytes) {
  write(std::string(62, 'b'), 0600);
  CommandKey key;
  std::string error;
  EXPECT_FALSE(load_key_file(path_, key, error));
  EXPECT_NE(error.find("at least 64"), std::string::npos);
}

TEST_F(KeyFileTest, RefusesNonHexText) {
  write(std::string(63, 'c') + "z", 0600);
  CommandKey key;
  std::string error;
  EXPECT_FALSE(load_key_file(path_, key, error));
  EXPECT_NE(error.find("not hex text"), std::string::npos);
}

TEST_F(KeyFileTest, CreatedKeyIsOwnerOnlyAndLoads) {
  std::string error;
  ASSERT_TRUE(create_key_file(path_, error)) << error;
  struct stat info {};
  ASSERT_EQ(::stat(path_.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
  CommandKey key;
  ASSERT_TRUE(load_key_file(path_, key, error)) << error;
  EXPECT_EQ(key.bytes.size(), kMinKeyBytes);
  EXPECT_FALSE(create_key_file(path_, error));  // never overwrites a key
}

}  // namespace
}  // namespace hitch::operator_io
