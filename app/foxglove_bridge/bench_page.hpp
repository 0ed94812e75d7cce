#pragma once
// The HTTP side of `hitch foxglove`: the bench page at `/` (one self-contained HTML file: its
// script and styles inline, nothing from the network) and 404 for every other path, 405 for
// methods other than GET and HEAD.
#include <string>

#include "app/foxglove_bridge/ws_server.hpp"

namespace hitch::foxglove_bridge {

HttpResponse serve_bench_page(const std::string& method, const std::string& path);

}  // namespace hitch::foxglove_bridge
