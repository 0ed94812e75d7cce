#include "hil/campaign/campaign_identity.hpp"

#include <fmt/core.h>
#include <openssl/evp.h>

#include <array>
#include <fstream>
#include <memory>
#include <sstream>

namespace hitch::hil::campaign {
namespace {

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace

std::string sha256_hex(std::string_view bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int length = 0;
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1 ||
      EVP_DigestUpdate(ctx.get(), bytes.data(), bytes.size()) != 1 ||
      EVP_DigestFinal_ex(ctx.get(), digest.data(), &length) != 1) {
    return {};
  }
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

nlohmann::json campaign_identity(const CampaignSpec& spec, const std::vector<DrawnRun>& runs) {
  std::string draws;
  for (const auto& run : runs) draws += fmt::format("{}\n{}\n{}\n", run.index, run.seed, run.scenario_yaml);
  return {{"spec_sha256", sha256_hex(file_bytes(spec.file))},
          {"base_sha256", sha256_hex(file_bytes(spec.base_file))},
          {"draws_sha256", sha256_hex(draws)}};
}

}  // namespace hitch::hil::campaign
