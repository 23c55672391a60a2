// glint view's HTTP face: the checks every request passes, the routes of the
// JSON API (documented in README.md, "glint view"), and the page's files.
#include <httplib.h>

#include <iostream>
#include <new>

#include "tools/view/access.h"
#include "tools/view/page_assets.h"
#include "tools/view/view.h"

namespace glint::view {

namespace {

using nlohmann::json;

// The page may load only what glint serves: no inline script, nothing from elsewhere.
const char* const kContentSecurityPolicy =
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob: data:; connect-src 'self'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

const char* content_type(const std::string& name) {
  auto ends_with = [&](const char* suffix) {
    const std::string tail = suffix;
    return name.size() >= tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (ends_with(".html")) return "text/html; charset=utf-8";
  if (ends_with(".js")) return "text/javascript; charset=utf-8";
  if (ends_with(".css")) return "text/css; charset=utf-8";
  if (ends_with(".svg")) return "image/svg+xml";
  return "application/octet-stream";
}

// Text from a request or a file need not be UTF-8; JSON spells what is not as U+FFFD.
std::string json_text(const json& body) {
  return body.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

void send_error(httplib::Response& response, int status, const std::string& message) {
  response.status = status;
  response.set_content(json_text(json{{"error", message}, {"status", status}}), "application/json");
}

void send_json(httplib::Response& response, const json& body) { response.set_content(json_text(body), "application/json"); }

PaneRequest pane_of(const httplib::Request& request) {
  PaneRequest pane;
  pane.pair = request.get_param_value("pair");
  pane.frame = request.get_param_value("frame");
  pane.size = request.get_param_value("size");
  return pane;
}

json body_json(const httplib::Request& request) {
  json body = json::parse(request.body, nullptr, false);
  if (body.is_discarded()) throw RequestError(400, "the request body is not JSON");
  return body;
}

// Runs one request's work; whatever it throws becomes an error answer, never the server's end.
template <typename Work>
httplib::Server::Handler guarded(Work work) {
  return [work](const httplib::Request& request, httplib::Response& response) {
    try {
      work(request, response);
    } catch (const RequestError& error) {
      send_error(response, error.status, error.what());
    } catch (const std::bad_alloc&) {
      send_error(response, 500, "out of memory while answering this request");
    } catch (const std::exception& error) {
      send_error(response, 500, error.what());
    } catch (...) {
      send_error(response, 500, "the request failed");
    }
  };
}

}  // namespace

struct Server::Routes {
  Workspace& workspace;
  ServerOptions options;
  std::string token;
  int port = 0;
  httplib::Server http;

  Routes(Workspace& given, const ServerOptions& chosen) : workspace(given), options(chosen), token(random_token()) {}

  // Host (DNS rebinding), Origin (other sites) and the token, in that order.
  httplib::Server::HandlerResponse admit(const httplib::Request& request, httplib::Response& response) {
    const bool any_address = options.host_given;
    if (!allowed_host(request.get_header_value("Host"), any_address, options.host)) {
      send_error(response, 403,
                 "the Host header '" + request.get_header_value("Host") +
                     "' is not this machine; open glint view as http://127.0.0.1:" + std::to_string(port) + "/");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (!allowed_origin(request.get_header_value("Origin"), any_address, options.host)) {
      send_error(response, 403, "requests from another site's page are refused");
      return httplib::Server::HandlerResponse::Handled;
    }
    const std::string from_query = request.get_param_value("token");
    const bool admitted = same_token(from_query, token) ||
                          same_token(cookie_value(request.get_header_value("Cookie"), kTokenCookie), token) ||
                          same_token(bearer_token(request.get_header_value("Authorization")), token);
    if (!admitted) {
      send_error(response, 403,
                 "glint view needs its token: open the URL it printed (http://127.0.0.1:" + std::to_string(port) +
                     "/?token=…), or send 'Authorization: Bearer TOKEN'");
      return httplib::Server::HandlerResponse::Handled;
    }
    // After the first load the token travels in a cookie scripts on other pages cannot read or send.
    if (same_token(from_query, token)) response.set_header("Set-Cookie", token_cookie(token));
    return httplib::Server::HandlerResponse::Unhandled;
  }

  void add_routes() {
    Workspace& work = workspace;
    auto asset = [](const std::string& name, httplib::Response& response) {
      const PageAsset* found = find_page_asset(name);
      if (found == nullptr) throw RequestError(404, "no page file '" + name + "'");
      response.set_content(std::string(reinterpret_cast<const char*>(found->bytes), found->size), content_type(name));
    };
    http.Get("/", guarded([asset](const httplib::Request&, httplib::Response& response) { asset("index.html", response); }));
    http.Get(R"(/page/([A-Za-z0-9_.-]+))", guarded([asset](const httplib::Request& request, httplib::Response& response) {
               asset(request.matches[1].str(), response);
             }));
    http.Get(R"(/files/([^/]+))", guarded([&work](const httplib::Request& request, httplib::Response& response) {
               std::string content;
               if (!work.input_file(request.matches[1].str(), content)) {
                 throw RequestError(404, "glint view serves only the files it was started on");
               }
               // Shown as text, never run: a student's page must not execute on this origin.
               response.set_header("Content-Security-Policy", "sandbox");
               response.set_content(content, "text/plain; charset=utf-8");
             }));
    http.Get("/api/info", guarded([&work](const httplib::Request&, httplib::Response& response) {
               send_json(response, work.info());
             }));
    http.Get("/api/source", guarded([&work](const httplib::Request& request, httplib::Response& response) {
               send_json(response, work.sources(pane_of(request)));
             }));
    http.Post("/api/source", guarded([&work](const httplib::Request& request, httplib::Response& response) {
                send_json(response, work.set_sources(pane_of(request), body_json(request)));
              }));
    http.Post("/api/save", guarded([&work](const httplib::Request& request, httplib::Response& response) {
                send_json(response, work.save(body_json(request)));
              }));
    http.Get("/api/render", guarded([&work](const httplib::Request& request, httplib::Response& response) {
               send_json(response, work.render_status(pane_of(request)));
             }));
    http.Get("/api/frame.png", guarded([&work](const httplib::Request& request, httplib::Response& response) {
               response.set_content(work.frame_png(pane_of(request)), "image/png");
             }));
    http.Get("/api/trace", guarded([&work](const httplib::Request& request, httplib::Response& response) {
               std::map<std::string, std::string> target;
               for (const char* name : {"x", "y", "layer", "vertex", "mesh"}) {
                 if (request.has_param(name)) target[name] = request.get_param_value(name);
               }
               response.set_content(work.trace_json(pane_of(request), target), "application/json");
             }));
    http.Post("/api/evaluate", guarded([&work](const httplib::Request& request, httplib::Response& response) {
                send_json(response, work.evaluate(pane_of(request), body_json(request)));
              }));
    http.Get("/api/check", guarded([&work](const httplib::Request& request, httplib::Response& response) {
               send_json(response, work.check(pane_of(request)));
             }));
    http.Get("/api/diff", guarded([&work](const httplib::Request& request, httplib::Response& response) {
               send_json(response, work.diff(pane_of(request)));
             }));
    http.Get("/api/reference.png", guarded([&work](const httplib::Request& request, httplib::Response& response) {
               response.set_content(work.reference_png(pane_of(request)), "image/png");
             }));
    auto show_query = [](const httplib::Request& request) {
      std::map<std::string, std::string> query;
      for (const char* name : {"expr", "map", "at", "range", "colormap", "legend"}) {
        if (request.has_param(name)) query[name] = request.get_param_value(name);
      }
      return query;
    };
    http.Get("/api/show", guarded([&work, show_query](const httplib::Request& request, httplib::Response& response) {
               send_json(response, work.show(pane_of(request), show_query(request)));
             }));
    http.Get("/api/show.png", guarded([&work, show_query](const httplib::Request& request, httplib::Response& response) {
               response.set_content(work.show_png(pane_of(request), show_query(request)), "image/png");
             }));
    http.Get("/api/heatmap.png", guarded([&work](const httplib::Request& request, httplib::Response& response) {
               response.set_content(work.heat_map_png(pane_of(request)), "image/png");
             }));
  }
};

Server::Server(Workspace& workspace, const ServerOptions& options)
    : routes_(std::make_unique<Routes>(workspace, options)) {
  httplib::Server& http = routes_->http;
  const size_t threads = options.threads;
  http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  http.set_payload_max_length(kMaxRequestBody);
  http.set_read_timeout(5, 0);
  http.set_write_timeout(5, 0);
  http.set_keep_alive_timeout(5);
  http.set_default_headers({{"Content-Security-Policy", kContentSecurityPolicy},
                            {"X-Content-Type-Options", "nosniff"},
                            {"X-Frame-Options", "DENY"},
                            {"Referrer-Policy", "no-referrer"},
                            {"Cache-Control", "no-store"}});
  Routes* routes = routes_.get();
  http.set_pre_routing_handler([routes](const httplib::Request& request, httplib::Response& response) {
    try {
      return routes->admit(request, response);
    } catch (...) {
      send_error(response, 400, "the request could not be read");
      return httplib::Server::HandlerResponse::Handled;
    }
  });
  // Errors httplib answers itself (404, 413, a malformed request) get a JSON body too.
  http.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& response) {
    if (response.body.empty()) {
      const int status = response.status;
      send_error(response, status,
                 status == 404   ? "no such page or API; see README.md, 'glint view'"
                 : status == 413 ? "the request is larger than glint view accepts (1 MiB)"
                                 : "the request was refused");
    }
    return httplib::Server::HandlerResponse::Handled;
  }));
  http.set_exception_handler([](const httplib::Request&, httplib::Response& response, std::exception_ptr) {
    send_error(response, 500, "the request failed");
  });
  routes_->add_routes();
  if (options.port == 0) {
    routes_->port = http.bind_to_any_port(options.host);
  } else if (http.bind_to_port(options.host, options.port)) {
    routes_->port = options.port;
  } else {
    routes_->port = -1;
  }
  if (routes_->port <= 0) {
    throw UsageError("cannot listen on " + options.host + ":" + std::to_string(options.port) +
                     (options.port == 0 ? "" : " (is the port in use? --port 0 picks a free one)"));
  }
}

Server::~Server() { stop(); }

int Server::port() const { return routes_->port; }

const std::string& Server::token() const { return routes_->token; }

std::string Server::url() const {
  const std::string& host = routes_->options.host;
  // An address that means every interface is reached here as 127.0.0.1.
  const std::string shown = host == "0.0.0.0" || host == "::" ? "127.0.0.1"
                            : host.find(':') != std::string::npos ? "[" + host + "]"
                                                                   : host;
  return "http://" + shown + ":" + std::to_string(routes_->port) + "/?token=" + routes_->token;
}

bool Server::run() { return routes_->http.listen_after_bind(); }

void Server::stop() {
  if (routes_->http.is_running()) routes_->http.stop();
}

}  // namespace glint::view
