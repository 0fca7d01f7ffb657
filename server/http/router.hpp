#pragma once
// The table of routes under /api/v1 and /: a method, a pattern of path segments ("{id}" matches one
// non-empty segment, "{id}.glb" one that ends in ".glb", giving the part before it), a handler and the
// summary the OpenAPI test compares against.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "http/api.hpp"

namespace fayin::http {

struct Route {
  std::string method;   // "GET"
  std::string pattern;  // "/api/v1/clips/{id}/audio.wav"
  std::string summary;  // one line
  Handler handler;
};

struct RouteMatch {
  const Route* route = nullptr;  // null: no route takes this path and method
  std::map<std::string, std::string> params;
  std::vector<std::string> allowed_methods;  // the path matched under these methods (for 405 + Allow)
};

class Router {
 public:
  // Adds a route; a second route with the same method and pattern replaces the first.
  void add(std::string method, std::string pattern, std::string summary, Handler handler);
  // The route for a method and a percent-decoded path. When the path matches but not the method,
  // route is null and allowed_methods lists the methods it matches under (405 rather than 404).
  RouteMatch match(std::string_view method, std::string_view path) const;
  const std::vector<Route>& routes() const { return routes_; }

 private:
  std::vector<Route> routes_;
};

}  // namespace fayin::http
