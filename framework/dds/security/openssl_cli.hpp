#pragma once
// Runs the `openssl` command-line tool (Debian's openssl package) for the certificate
// authority work of `hitch security`: key generation, signing, CRLs and S/MIME. Its own
// diagnostics come back as the error text; nothing here throws.
#include <string>
#include <vector>

namespace hitch::dds::security {

// Runs `openssl ARGS...` with no shell; true when it exits 0. On failure `error` holds the
// command's first argument and openssl's own output.
bool run_openssl(const std::vector<std::string>& args, std::string& error);

}  // namespace hitch::dds::security
