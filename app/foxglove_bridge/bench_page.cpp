#include "app/foxglove_bridge/bench_page.hpp"

#include "app/foxglove_bridge/bench_page_html.hpp"

namespace hitch::foxglove_bridge {

HttpResponse serve_bench_page(const std::string& method, const std::string& path) {
  HttpResponse r;
  if (method != "GET" && method != "HEAD") {
    r.status = 405;
    r.body = "405 method not allowed: the bench page is read with GET\n";
    return r;
  }
  const std::string file = path.substr(0, path.find('?'));  // a query string names no other file
  if (file == "/" || file == "/index.html") {
    r.status = 200;
    r.content_type = "text/html; charset=utf-8";
    r.body = kBenchPageHtml;
    return r;
  }
  r.status = 404;
  r.body = "404 not found: " + path.substr(0, 200) + " (the bench page is at /)\n";
  return r;
}

}  // namespace hitch::foxglove_bridge
