// glint view's HTTP API and its security, through a real HTTP client
// (cpp-httplib's) and raw sockets against the real server: the token, the
// cookie, the Host and Origin checks, path traversal, bounded requests, a
// few hundred malformed requests that must not bring it down, and the
// answers themselves (trace as `glint trace --json` prints it, the frame as
// `glint render` draws it, diagnostics of an edit, the step budget, the
// debugger's watches and quad, llvmpipe's frame and the heat map, saving).
#include <gtest/gtest.h>
#include <httplib.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "glint_process.h"
#include "runtime/image.h"
#include "tools/view/access.h"
#include "tools/view/view.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using glint::testing_support::glint_command;
using glint::testing_support::run_command;

const fs::path kSamples = fs::path(GLINT_SOURCE_DIR) / "samples";

std::string read_text(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

std::string quoted(const std::string& text) { return "'" + text + "'"; }

// A folder of its own, removed afterwards, with a copy of a sample page (edits and saves touch only the copy).
struct Scratch {
  fs::path folder;
  Scratch() {
    char name[] = "/tmp/glint-view-test-XXXXXX";
    folder = mkdtemp(name);
  }
  ~Scratch() { fs::remove_all(folder); }
  fs::path copy(const fs::path& from) {
    const fs::path to = folder / from.filename();
    fs::copy_file(from, to, fs::copy_options::overwrite_existing);
    return to;
  }
};

// The server on a thread of this test, on a free port.
struct RunningView {
  std::unique_ptr<glint::view::Workspace> workspace;
  std::unique_ptr<glint::view::Server> server;
  std::thread thread;

  explicit RunningView(const std::string& input, const std::string& size = "500x500") {
    glint::SceneOptions scene;
    scene.input = input;
    scene.size = size;
    workspace = std::make_unique<glint::view::Workspace>(scene);
    server = std::make_unique<glint::view::Server>(*workspace, glint::view::ServerOptions{});
    thread = std::thread([this] { server->run(); });
    // Listening once it answers.
    for (int attempt = 0; attempt < 200; ++attempt) {
      if (client()->Get("/api/info")) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ~RunningView() {
    server->stop();
    thread.join();
  }
  int port() const { return server->port(); }
  const std::string& token() const { return server->token(); }
  // A client that sends the token; `with_token` false sends none.
  std::unique_ptr<httplib::Client> client(bool with_token = true) const {
    auto made = std::make_unique<httplib::Client>("127.0.0.1", port());
    made->set_read_timeout(120, 0);
    if (with_token) made->set_default_headers({{"Authorization", "Bearer " + token()}});
    return made;
  }
};

// Sends `bytes` as they are and returns the status of the answer, or -1 when the server closed without one.
// With `end_sending` the client closes its side after the bytes, as a client sending garbage and leaving would.
int raw_request(int port, const std::string& bytes, std::string* answer = nullptr, bool end_sending = false) {
  const int socket_fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  timeval timeout{20, 0};
  setsockopt(socket_fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  if (connect(socket_fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    close(socket_fd);
    return -2;
  }
  size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t count = send(socket_fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (count <= 0) break;
    sent += static_cast<size_t>(count);
  }
  if (end_sending) shutdown(socket_fd, SHUT_WR);
  std::string received;
  char buffer[4096];
  ssize_t count;
  while ((count = recv(socket_fd, buffer, sizeof buffer, 0)) > 0) received.append(buffer, static_cast<size_t>(count));
  close(socket_fd);
  if (answer) *answer = received;
  if (received.compare(0, 5, "HTTP/") != 0) return -1;
  return std::atoi(received.c_str() + received.find(' ') + 1);
}

std::string get_request(int port, const std::string& target, const std::string& token, const std::string& host = "") {
  return "GET " + target + " HTTP/1.1\r\nHost: " + (host.empty() ? "127.0.0.1:" + std::to_string(port) : host) +
         "\r\nAuthorization: Bearer " + token + "\r\nConnection: close\r\n\r\n";
}

const std::string kPhongPair = "#phong.vert,phong_phong.frag";

TEST(ViewAccess, HostsOriginsCookiesAndTokens) {
  using namespace glint::view;
  EXPECT_TRUE(allowed_host("localhost:8080", false, "127.0.0.1"));
  EXPECT_TRUE(allowed_host("127.0.0.1:1", false, "127.0.0.1"));
  EXPECT_TRUE(allowed_host("[::1]:80", false, "127.0.0.1"));
  EXPECT_TRUE(allowed_host("LOCALHOST", false, "127.0.0.1"));
  EXPECT_FALSE(allowed_host("evil.example:8080", false, "127.0.0.1"));
  EXPECT_FALSE(allowed_host("localhost.evil.example", false, "127.0.0.1"));
  EXPECT_FALSE(allowed_host("127.0.0.1:80x", false, "127.0.0.1"));
  EXPECT_FALSE(allowed_host("", false, "127.0.0.1"));
  EXPECT_FALSE(allowed_host("192.168.1.5:80", false, "127.0.0.1"));
  EXPECT_TRUE(allowed_host("192.168.1.5:80", true, "0.0.0.0"));
  EXPECT_TRUE(allowed_host("myhost:80", true, "myhost"));
  EXPECT_FALSE(allowed_host("rebound.example:80", true, "0.0.0.0"));
  EXPECT_FALSE(allowed_host("999.1.1.1", true, "0.0.0.0"));
  EXPECT_TRUE(allowed_origin("", false, "127.0.0.1"));
  EXPECT_TRUE(allowed_origin("http://127.0.0.1:5000", false, "127.0.0.1"));
  EXPECT_FALSE(allowed_origin("http://evil.example", false, "127.0.0.1"));
  EXPECT_FALSE(allowed_origin("null", false, "127.0.0.1"));
  EXPECT_FALSE(allowed_origin("http://127.0.0.1:5000/x", false, "127.0.0.1"));
  EXPECT_EQ(cookie_value("a=1; glint_view_token=abc; b=2", kTokenCookie), "abc");
  EXPECT_EQ(cookie_value("glint_view_tokenx=abc", kTokenCookie), "");
  EXPECT_EQ(bearer_token("Bearer  xyz "), "xyz");
  EXPECT_EQ(bearer_token("Basic xyz"), "");
  const std::string token = random_token();
  EXPECT_EQ(token.size(), 32u);
  EXPECT_NE(token, random_token());
  EXPECT_TRUE(same_token(token, token));
  EXPECT_FALSE(same_token(token.substr(0, 31), token));
  EXPECT_FALSE(same_token("", ""));
  EXPECT_TRUE(is_loopback("127.0.0.1"));
  EXPECT_FALSE(is_loopback("0.0.0.0"));
  const std::string cookie = token_cookie(token);
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
}

TEST(ViewServer, EveryRequestNeedsTheTokenOrItsCookie) {
  Scratch scratch;
  const fs::path page = scratch.copy(kSamples / "w06_task2_phong.html");
  RunningView view(page.string() + kPhongPair);
  for (const char* path : {"/", "/api/info", "/api/frame.png", "/api/trace?x=250&y=190", "/page/main.js", "/files/w06_task2_phong.html"}) {
    const auto answer = view.client(false)->Get(path);
    ASSERT_TRUE(answer) << path;
    EXPECT_EQ(answer->status, 403) << path;
    EXPECT_EQ(answer->body.find("void main"), std::string::npos) << path;
  }
  EXPECT_EQ(view.client(false)->Get("/api/info?token=0123")->status, 403);
  EXPECT_EQ(view.client(false)->Post("/api/source", "{}", "application/json")->status, 403);

  // The first load with the token sets the cookie; later requests may carry only it.
  const auto first = view.client(false)->Get("/?token=" + view.token());
  ASSERT_TRUE(first);
  EXPECT_EQ(first->status, 200);
  const std::string cookie = first->get_header_value("Set-Cookie");
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
  const std::string pair = cookie.substr(0, cookie.find(';'));
  const auto with_cookie = view.client(false)->Get("/api/info", {{"Cookie", "other=1; " + pair}});
  ASSERT_TRUE(with_cookie);
  EXPECT_EQ(with_cookie->status, 200);
  EXPECT_EQ(json::parse(with_cookie->body)["kind"], "page");
  EXPECT_NE(first->get_header_value("Content-Security-Policy").find("script-src 'self'"), std::string::npos);
}

TEST(ViewServer, HostAndOriginMustBeThisMachine) {
  RunningView view("");
  EXPECT_EQ(raw_request(view.port(), get_request(view.port(), "/api/info", view.token())), 200);
  EXPECT_EQ(raw_request(view.port(), get_request(view.port(), "/api/info", view.token(), "localhost:" + std::to_string(view.port()))), 200);
  std::string answer;
  // A DNS name rebound to 127.0.0.1 still says its own name in Host.
  EXPECT_EQ(raw_request(view.port(), get_request(view.port(), "/api/info", view.token(), "attacker.example:80"), &answer), 403);
  EXPECT_NE(answer.find("not this machine"), std::string::npos);
  const auto from_elsewhere = view.client()->Get("/api/info", {{"Origin", "http://attacker.example"}});
  ASSERT_TRUE(from_elsewhere);
  EXPECT_EQ(from_elsewhere->status, 403);
  const auto own = view.client()->Get("/api/info", {{"Origin", "http://127.0.0.1:" + std::to_string(view.port())}});
  EXPECT_EQ(own->status, 200);
}

TEST(ViewServer, OnlyTheInputFilesAreServedAndTraversalGetsNothing) {
  Scratch scratch;
  const fs::path page = scratch.copy(kSamples / "w06_task2_phong.html");
  std::ofstream(scratch.folder / "secret.txt") << "root:x:0:0";
  RunningView view(page.string() + kPhongPair);
  const auto own = view.client()->Get("/files/w06_task2_phong.html");
  ASSERT_TRUE(own);
  EXPECT_EQ(own->status, 200);
  EXPECT_EQ(own->body, read_text(page));
  EXPECT_NE(own->get_header_value("Content-Type").find("text/plain"), std::string::npos);
  for (const std::string& target : std::vector<std::string>{"/files/secret.txt", "/files/../secret.txt", "/files/..%2fsecret.txt", "/files/%2e%2e%2f%2e%2e%2fetc%2fpasswd",
        "/files/../../../../etc/passwd", "/page/../../../etc/passwd", "/page/..%2f..%2fCMakeLists.txt",
        "/page/%2e%2e/view.h", "/../../../etc/passwd", "/files/w06_task2_phong.html/../secret.txt",
        "/files/....//....//etc/passwd", "/files//etc/passwd", "/api/../files/secret.txt"}) {
    std::string answer;
    const int status = raw_request(view.port(), get_request(view.port(), target, view.token()), &answer);
    EXPECT_TRUE(status == 403 || status == 404 || status == 400) << target << " answered " << status;
    EXPECT_EQ(answer.find("root:x"), std::string::npos) << target;
  }
}

TEST(ViewServer, RequestsAreBounded) {
  RunningView view("");
  const std::string large(2 * 1024 * 1024, 'x');
  const auto answer = view.client()->Post("/api/source", large, "application/json");
  ASSERT_TRUE(answer);
  EXPECT_EQ(answer->status, 413);
  const std::string long_target = "/api/info?padding=" + std::string(20000, 'a');
  const int status = raw_request(view.port(), get_request(view.port(), long_target, view.token()));
  EXPECT_TRUE(status == 414 || status == 400 || status == -1) << status;
  const auto too_big = view.client()->Get("/api/render?size=4000x4000");
  EXPECT_EQ(too_big->status, 400);
  EXPECT_NE(too_big->body.find("at most 2048"), std::string::npos);
  json shader = {{"sources", {{{"file", "lecture:gouraud.frag"}, {"id", ""}, {"text", std::string(300 * 1024, ' ')}}}}};
  EXPECT_EQ(view.client()->Post("/api/source", shader.dump(), "application/json")->status, 413);
}

TEST(ViewServer, TraceIsWhatGlintTracePrints) {
  Scratch scratch;
  const std::string input = scratch.copy(kSamples / "w06_task2_phong.html").string() + kPhongPair;
  RunningView view(input);
  const auto answer = view.client()->Get("/api/trace?x=250&y=190");
  ASSERT_TRUE(answer);
  ASSERT_EQ(answer->status, 200) << answer->body;
  const auto printed = run_command(glint_command("trace " + quoted(input) + " --size 500x500 --pixel 250,190 --json"));
  ASSERT_EQ(printed.exit_code, 0);
  EXPECT_EQ(answer->body, printed.output);
  const json trace = json::parse(answer->body);
  ASSERT_EQ(trace["schema"], "glint-trace/2");
  ASSERT_GT(trace["steps"].size(), 5u);

  // A layer by number and a vertex of the triangle, as glint trace prints them too.
  const auto layer = view.client()->Get("/api/trace?x=250&y=190&layer=0");
  const auto layer_printed = run_command(glint_command("trace " + quoted(input) + " --size 500x500 --pixel 250,190 --layer 0 --json"));
  EXPECT_EQ(layer->body, layer_printed.output);
  const int vertex = trace["vertices"][1]["vertex"];
  const auto vertex_answer = view.client()->Get("/api/trace?vertex=" + std::to_string(vertex) + "&mesh=0");
  const auto vertex_printed = run_command(glint_command("trace " + quoted(input) + " --size 500x500 --vertex-index " +
                                                        std::to_string(vertex) + " --mesh 0 --json"));
  ASSERT_EQ(vertex_answer->status, 200);
  EXPECT_EQ(vertex_answer->body, vertex_printed.output);

  // Another pair of the page and another frame: the same as glint trace given that pair and frame.
  const std::string other = input.substr(0, input.find('#')) + "#phong.vert,phong_lambert.frag";
  const auto paired = view.client()->Get("/api/trace?x=250&y=190&pair=phong.vert,phong_lambert.frag&frame=37");
  const auto paired_printed =
      run_command(glint_command("trace " + quoted(other) + " --size 500x500 --frame 37 --pixel 250,190 --json"));
  EXPECT_EQ(paired->body, paired_printed.output);
  EXPECT_NE(paired->body, answer->body);

  const auto outside = view.client()->Get("/api/trace?x=500&y=10");
  EXPECT_EQ(outside->status, 400);
  EXPECT_NE(outside->body.find("outside the 500x500 image"), std::string::npos);
}

TEST(ViewServer, FrameIsWhatGlintRenderDraws) {
  Scratch scratch;
  const std::string input = scratch.copy(kSamples / "w06_task2_phong.html").string() + kPhongPair;
  RunningView view(input);
  const auto answer = view.client()->Get("/api/frame.png?size=320x200&frame=12");
  ASSERT_TRUE(answer);
  ASSERT_EQ(answer->status, 200);
  EXPECT_EQ(answer->get_header_value("Content-Type"), "image/png");
  int width = 0, height = 0;
  const std::vector<uint8_t> served =
      glint::read_png_memory(std::vector<uint8_t>(answer->body.begin(), answer->body.end()), width, height);
  EXPECT_EQ(width, 320);
  EXPECT_EQ(height, 200);
  const fs::path drawn = scratch.folder / "drawn.png";
  ASSERT_EQ(run_command(glint_command("render " + quoted(input) + " --size 320x200 --frame 12 -q -o " + quoted(drawn.string()))).exit_code, 0);
  int drawn_width = 0, drawn_height = 0;
  EXPECT_EQ(served, glint::read_png(drawn.string(), drawn_width, drawn_height));
  const json status = json::parse(view.client()->Get("/api/render?size=320x200&frame=12")->body);
  EXPECT_TRUE(status["ok"]);
  EXPECT_EQ(status["width"], 320);
}

// A whole frame of an expression is what glint render --show draws, with --json's statistics.
TEST(ViewServer, ShowIsWhatGlintRenderShowDraws) {
  Scratch scratch;
  const std::string input = scratch.copy(kSamples / "w06_task2_phong.html").string() + kPhongPair;
  RunningView view(input);
  const auto statistics = view.client()->Get("/api/show?size=160x120&expr=dot(N,%20L)");
  ASSERT_TRUE(statistics);
  ASSERT_EQ(statistics->status, 200) << statistics->body;
  const json shown = json::parse(statistics->body);
  const auto answer = view.client()->Get("/api/show.png?size=160x120&expr=dot(N,%20L)");
  ASSERT_TRUE(answer);
  ASSERT_EQ(answer->status, 200);
  EXPECT_EQ(answer->get_header_value("Content-Type"), "image/png");
  int width = 0, height = 0;
  const std::vector<uint8_t> served =
      glint::read_png_memory(std::vector<uint8_t>(answer->body.begin(), answer->body.end()), width, height);
  const fs::path drawn = scratch.folder / "shown.png";
  const auto command = run_command(glint_command("render " + quoted(input) + " --size 160x120 --show 'dot(N, L)' --json -o " +
                                                 quoted(drawn.string())));
  ASSERT_EQ(command.exit_code, 0) << command.output;
  int drawn_width = 0, drawn_height = 0;
  EXPECT_EQ(served, glint::read_png(drawn.string(), drawn_width, drawn_height));
  EXPECT_EQ(width, drawn_width);
  const json printed = json::parse(command.output.substr(command.output.find('{')), nullptr, false);
  ASSERT_TRUE(printed.is_object()) << command.output;
  shown.contains("summary") ? void() : ADD_FAILURE() << shown.dump();
  json without_summary = shown;
  without_summary.erase("summary");
  EXPECT_EQ(without_summary, printed);

  // A map; then what a script gets wrong is answered, and the server goes on.
  EXPECT_EQ(view.client()->Get("/api/show.png?size=160x120&map=cost")->status, 200);
  const auto unknown = view.client()->Get("/api/show?size=160x120&expr=no_such_name");
  EXPECT_EQ(unknown->status, 400);
  EXPECT_NE(unknown->body.find("no_such_name"), std::string::npos) << unknown->body;
  EXPECT_EQ(view.client()->Get("/api/show?size=160x120")->status, 400);
  EXPECT_EQ(view.client()->Get("/api/show?size=160x120&expr=N&at=12x")->status, 400);
  EXPECT_EQ(view.client()->Get("/api/show?size=160x120&expr=N&map=cost")->status, 400);
  EXPECT_EQ(view.client()->Get("/api/frame.png?size=160x120")->status, 200);
}

TEST(ViewServer, EditsRunAgainWithDiagnosticsAtTheirLines) {
  Scratch scratch;
  const fs::path page = scratch.copy(kSamples / "w06_task2_phong.html");
  const std::string original = read_text(page);
  RunningView view(page.string() + kPhongPair);
  const json sources = json::parse(view.client()->Get("/api/source")->body);
  const json fragment = sources["materials"][0]["fragment"];
  EXPECT_EQ(fragment["id"], "phong_phong.frag");
  std::string text = fragment["text"];
  const std::string good = "vec3 N = normalize( normal_vector );";
  ASSERT_NE(text.find(good), std::string::npos);
  // The page's own line of the statement.
  const uint32_t line = fragment["first_line"].get<uint32_t>() +
                        static_cast<uint32_t>(std::count(text.begin(), text.begin() + static_cast<long>(text.find(good)), '\n'));
  text.replace(text.find(good), good.size(), "vec3 N = normalize( normal_vectr );");
  const json edit = {{"sources", {{{"file", fragment["file"]}, {"id", fragment["id"]}, {"text", text}}}}};
  const auto answer = view.client()->Post("/api/source", edit.dump(), "application/json");
  ASSERT_TRUE(answer);
  ASSERT_EQ(answer->status, 200) << answer->body;
  const json status = json::parse(answer->body);
  EXPECT_FALSE(status["compiles"]);
  bool found = false;
  for (const json& diagnostic : status["diagnostics"]) {
    if (diagnostic["severity"] != "error") continue;
    found = true;
    EXPECT_EQ(diagnostic["line"], line);
    EXPECT_NE(diagnostic["message"].get<std::string>().find("normal_vectr"), std::string::npos);
    EXPECT_FALSE(diagnostic["hint"].get<std::string>().empty());
  }
  EXPECT_TRUE(found) << answer->body;
  EXPECT_EQ(view.client()->Get("/api/frame.png")->status, 422);
  // Every tool sees the edit, and the file on disk is untouched.
  const json edited = json::parse(view.client()->Get("/api/source")->body);
  EXPECT_EQ(edited["materials"][0]["fragment"]["text"], text);
  EXPECT_TRUE(edited["materials"][0]["fragment"]["edited"]);
  EXPECT_EQ(read_text(page), original);

  // Back to the file's text.
  const json revert = {{"sources", {{{"file", fragment["file"]}, {"id", fragment["id"]}, {"revert", true}}}}};
  const json reverted = json::parse(view.client()->Post("/api/source", revert.dump(), "application/json")->body);
  EXPECT_TRUE(reverted["ok"]);
  EXPECT_EQ(view.client()->Get("/api/frame.png")->status, 200);

  const json unknown = {{"sources", {{{"file", "elsewhere.frag"}, {"text", "void main() {}"}}}}};
  EXPECT_EQ(view.client()->Post("/api/source", unknown.dump(), "application/json")->status, 400);
}

TEST(ViewServer, AShaderThatNeverEndsStopsAtTheStepBudget) {
  RunningView view("", "64x64");
  const json sources = json::parse(view.client()->Get("/api/source")->body);
  const json fragment = sources["materials"][0]["fragment"];
  const std::string endless =
      "varying vec3 point_color;\nvoid main()\n{\n    float s = 0.0;\n    for ( int i = 0; i < 2000000000; i++ ) { s += point_color.x; }\n"
      "    gl_FragColor = vec4( s );\n}\n";
  const json edit = {{"sources", {{{"file", fragment["file"]}, {"id", fragment["id"]}, {"text", endless}}}}};
  const auto started = std::chrono::steady_clock::now();
  const json status = json::parse(view.client()->Post("/api/source", edit.dump(), "application/json")->body);
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(60));
  EXPECT_TRUE(status["compiles"]);
  EXPECT_FALSE(status["ok"]);
  ASSERT_TRUE(status["stopped"].is_object()) << status.dump();
  EXPECT_EQ(status["stopped"]["line"], 5);
  EXPECT_NE(status["stopped"]["message"].get<std::string>().find("step budget"), std::string::npos);
  const auto frame = view.client()->Get("/api/frame.png");
  EXPECT_EQ(frame->status, 422);
  EXPECT_NE(frame->body.find("step budget"), std::string::npos);
  EXPECT_EQ(view.client()->Get("/api/trace?x=32&y=32")->status, 422);
}

// C's %.6g of a trace number: what the debugger prints.
std::string number_text(const json& value) {
  if (value.is_string()) return value.get<std::string>() == "NaN" ? "nan" : value.get<std::string>() == "Infinity" ? "inf" : "-inf";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value.get<double>());
  return text;
}

std::string vector_text(const json& value) {
  std::string text = "(";
  for (size_t i = 0; i < value.size(); ++i) text += (i ? ", " : "") + number_text(value[i]);
  return text + ")";
}

TEST(ViewServer, WatchesAndTheQuadComeFromTheDebuggerAtTheSameStop) {
  Scratch scratch;
  const std::string input = scratch.copy(kSamples / "w06_task2_phong.html").string() + kPhongPair;
  RunningView view(input);
  const json trace = json::parse(view.client()->Get("/api/trace?x=250&y=190")->body);
  // The end: the debugger's gl_FragColor is the trace's.
  json request = {{"x", 250}, {"y", 190}, {"layer", trace["layer"]}, {"stop", 100000}, {"expressions", {"gl_FragColor", "N", "dot("}}};
  json answer = json::parse(view.client()->Post("/api/evaluate", request.dump(), "application/json")->body);
  EXPECT_TRUE(answer["finished"]);
  EXPECT_FALSE(answer.contains("line"));
  EXPECT_EQ(answer["values"][0]["value"], vector_text(trace["outputs"]["gl_FragColor"]));
  EXPECT_TRUE(answer["values"][2].contains("error"));

  // Stop 2 is before the third line of main: C and L are written, N not yet.
  request["stop"] = 2;
  request["expressions"] = {"L", "N"};
  request["quad"] = "L";
  answer = json::parse(view.client()->Post("/api/evaluate", request.dump(), "application/json")->body);
  EXPECT_EQ(answer["stop"], 2);
  EXPECT_EQ(answer["line"], trace["steps"][2]["line"]);
  EXPECT_EQ(answer["values"][0]["value"], vector_text(trace["steps"][1]["values"][0]["value"]));
  EXPECT_NE(answer["values"][1]["error"].get<std::string>().find("not been assigned"), std::string::npos);
  const json quad = answer["quad"];
  ASSERT_EQ(quad["lanes"].size(), 4u) << quad.dump();
  int traced = 0;
  for (const json& lane : quad["lanes"]) {
    if (!lane["traced"]) continue;
    ++traced;
    EXPECT_EQ(lane["x"], 250);
    EXPECT_EQ(lane["y"], 190);
    EXPECT_EQ(lane["value"], answer["values"][0]["value"]);
  }
  EXPECT_EQ(traced, 1);
  EXPECT_TRUE(quad.contains("dFdx"));
  EXPECT_TRUE(quad.contains("dFdy"));

  // Back to stop 1, then a vertex of the triangle.
  request["stop"] = 1;
  answer = json::parse(view.client()->Post("/api/evaluate", request.dump(), "application/json")->body);
  EXPECT_NE(answer["values"][0]["error"].get<std::string>().find("not been assigned"), std::string::npos);
  const int vertex = trace["vertices"][0]["vertex"];
  const json vertex_trace = json::parse(view.client()->Get("/api/trace?mesh=0&vertex=" + std::to_string(vertex))->body);
  const json vertex_request = {{"mesh", 0}, {"vertex", vertex}, {"stop", 100000}, {"expressions", {"gl_Position"}}};
  answer = json::parse(view.client()->Post("/api/evaluate", vertex_request.dump(), "application/json")->body);
  EXPECT_EQ(answer["values"][0]["value"], vector_text(vertex_trace["outputs"]["gl_Position"]));
}

TEST(ViewServer, LlvmpipesFrameAndTheHeatMap) {
  Scratch scratch;
  const std::string input = scratch.copy(kSamples / "w06_task2_phong.html").string() + kPhongPair;
  RunningView view(input, "200x200");
  const auto diff = view.client()->Get("/api/diff");
  ASSERT_EQ(diff->status, 200) << diff->body;
  const json report = json::parse(diff->body);
  EXPECT_EQ(report["driver"], "llvmpipe");
  EXPECT_TRUE(report["pass"]);
  ASSERT_EQ(report["legend"].size(), 10u);
  EXPECT_EQ(report["legend"][0]["color"], json::array({40, 40, 40}));   // identical
  EXPECT_EQ(report["legend"][8]["color"], json::array({255, 0, 255}));  // one side only
  int width = 0, height = 0;
  const auto reference = view.client()->Get("/api/reference.png");
  ASSERT_EQ(reference->status, 200);
  const std::vector<uint8_t> served =
      glint::read_png_memory(std::vector<uint8_t>(reference->body.begin(), reference->body.end()), width, height);
  EXPECT_EQ(width, 200);
  const fs::path drawn = scratch.folder / "llvmpipe.png";
  ASSERT_EQ(run_command(glint_command("render " + quoted(input) + " --size 200x200 --driver llvmpipe -q -o " + quoted(drawn.string()))).exit_code, 0);
  EXPECT_EQ(served, glint::read_png(drawn.string(), width, height));
  const auto heat = view.client()->Get("/api/heatmap.png");
  ASSERT_EQ(heat->status, 200);
  const std::vector<uint8_t> heat_pixels =
      glint::read_png_memory(std::vector<uint8_t>(heat->body.begin(), heat->body.end()), width, height);
  EXPECT_EQ(heat_pixels.size(), 200u * 200u * 4u);
}

TEST(ViewServer, SavingWritesTheFileAndKeepsABackup) {
  Scratch scratch;
  const fs::path page = scratch.copy(kSamples / "w06_task2_phong.html");
  const std::string original = read_text(page);
  RunningView view(page.string() + kPhongPair);
  const json fragment = json::parse(view.client()->Get("/api/source")->body)["materials"][0]["fragment"];
  const json nothing = {{"file", fragment["file"]}, {"id", fragment["id"]}};
  EXPECT_EQ(view.client()->Post("/api/save", nothing.dump(), "application/json")->status, 409);
  std::string text = fragment["text"];
  text.replace(text.find("float ks = 0.8;"), 15, "float ks = 0.6;");
  const json edit = {{"sources", {{{"file", fragment["file"]}, {"id", fragment["id"]}, {"text", text}}}}};
  ASSERT_EQ(view.client()->Post("/api/source", edit.dump(), "application/json")->status, 200);
  EXPECT_EQ(read_text(page), original);
  const auto saved = view.client()->Post("/api/save", nothing.dump(), "application/json");
  ASSERT_EQ(saved->status, 200) << saved->body;
  EXPECT_EQ(read_text(page.string() + ".bak"), original);
  std::string expected = original;
  const size_t block = expected.find("id=\"phong_phong.frag\"");
  expected.replace(expected.find("float ks = 0.8;", block), 15, "float ks = 0.6;");
  EXPECT_EQ(read_text(page), expected);
  // The lambert block has its own ks-free text; only the saved block changed.
  EXPECT_EQ(json::parse(view.client()->Get("/api/source")->body)["materials"][0]["fragment"]["edited"], false);
}

TEST(ViewServer, SavingIntoASceneChangesOnlyThatMaterial) {
  Scratch scratch;
  const fs::path scene = scratch.copy(kSamples / "scenes" / "shapes_blinn_phong.json");
  const json before = json::parse(read_text(scene));
  RunningView view(scene.string(), "100x100");
  const json materials = json::parse(view.client()->Get("/api/source")->body)["materials"];
  ASSERT_GE(materials.size(), 2u);
  // The second material shares its shader text with the first; only it may change.
  const json fragment = materials[1]["fragment"];
  EXPECT_EQ(fragment["text"], materials[0]["fragment"]["text"]);
  std::string text = fragment["text"];
  text += "\n// edited in glint view\n";
  const json edit = {{"sources", {{{"file", fragment["file"]}, {"id", ""}, {"text", text}}}}};
  ASSERT_EQ(view.client()->Post("/api/source", edit.dump(), "application/json")->status, 200);
  const auto saved = view.client()->Post("/api/save", json{{"file", fragment["file"]}}.dump(), "application/json");
  ASSERT_EQ(saved->status, 200) << saved->body;
  const json after = json::parse(read_text(scene));
  size_t changed = 0;
  for (size_t i = 0; i < before["materials"].size(); ++i) {
    changed += before["materials"][i] != after["materials"][i];
  }
  EXPECT_EQ(changed, 1u);
  json expected = before;
  for (json& material : expected["materials"]) {
    if (material["name"] == materials[1]["name"]) material["fragmentShader"] = text;
  }
  EXPECT_EQ(after, expected);
}

TEST(ViewServer, CheckFindingsNameTheirPixelAndLine) {
  Scratch scratch;
  const fs::path page = scratch.folder / "nan.html";
  std::ofstream(page) << "<script type=\"x-shader/x-vertex\" id=\"v\">\nvarying vec3 n;\nvoid main() { n = normal; "
                         "gl_Position = projectionMatrix * modelViewMatrix * vec4( position, 1.0 ); }\n</script>\n"
                         "<script type=\"x-shader/x-fragment\" id=\"f\">\nvarying vec3 n;\nvoid main() {\n"
                         "  float x = sqrt( n.x );\n  gl_FragColor = vec4( x, 0.0, 0.0, 1.0 );\n}\n</script>\n";
  RunningView view(page.string(), "100x100");
  const auto answer = view.client()->Get("/api/check");
  ASSERT_EQ(answer->status, 200);
  const json report = json::parse(answer->body);
  const auto printed = run_command(glint_command("check " + quoted(page.string()) + " --size 100x100 --json"));
  EXPECT_EQ(report, json::parse(printed.output));
  bool located = false;
  for (const json& finding : report["findings"]) {
    if (finding["line"] == 8 && finding.contains("pixel")) located = true;
  }
  EXPECT_TRUE(located) << report.dump(1);
}

// A few hundred malformed requests: each gets an answer or a closed connection, never a crash or 5xx, and
// the server answers a good request afterwards.
TEST(ViewServer, MalformedRequestsNeverBringItDown) {
  Scratch scratch;
  const std::string input = scratch.copy(kSamples / "w06_task2_phong.html").string() + kPhongPair;
  RunningView view(input, "64x64");
  const int port = view.port();
  const std::string auth = "Authorization: Bearer " + view.token() + "\r\n";
  const std::string host = "Host: 127.0.0.1:" + std::to_string(port) + "\r\n";
  std::mt19937 random(20240518);
  int requests = 0;
  auto expect_answered = [&](const std::string& bytes, const std::string& what) {
    ++requests;
    const int status = raw_request(port, bytes, nullptr, true);
    EXPECT_NE(status, -2) << what << ": the server is gone";
    EXPECT_TRUE(status == -1 || (status >= 200 && status < 500)) << what << " answered " << status;
  };
  for (int i = 0; i < 100; ++i) {
    std::string bytes(static_cast<size_t>(random() % 600), '\0');
    for (char& c : bytes) c = static_cast<char>(random() % 256);
    expect_answered(bytes, "random bytes " + std::to_string(i));
  }
  // Valid requests with a few bytes changed, or cut short.
  const std::vector<std::string> valid = {
      "GET /api/trace?x=32&y=32&layer=0 HTTP/1.1\r\n" + host + auth + "\r\n",
      "GET /api/render?size=64x64&frame=3 HTTP/1.1\r\n" + host + auth + "\r\n",
      "POST /api/evaluate HTTP/1.1\r\n" + host + auth + "Content-Type: application/json\r\nContent-Length: 52\r\n\r\n"
      "{\"x\": 32, \"y\": 32, \"stop\": 2, \"expressions\": [\"N\"]}",
  };
  for (int i = 0; i < 120; ++i) {
    std::string bytes = valid[static_cast<size_t>(i) % valid.size()];
    if (i % 4 == 3) {
      bytes.resize(static_cast<size_t>(random()) % bytes.size());
    } else {
      for (int change = 0, changes = 1 + static_cast<int>(random() % 4); change < changes; ++change) {
        bytes[static_cast<size_t>(random()) % bytes.size()] = static_cast<char>(random() % 256);
      }
    }
    expect_answered(bytes, "changed request " + std::to_string(i) + ": " + bytes.substr(0, 60));
  }
  const std::vector<std::string> heads = {
      "GET\r\n\r\n", "GET / HTTP/9.9\r\n\r\n", "BREW /api/info HTTP/1.1\r\n" + host + auth + "\r\n",
      "GET /api/info\r\n" + host + auth + "\r\n", "GET /api/%zz HTTP/1.1\r\n" + host + auth + "\r\n",
      "GET /api/trace?x=%&y=%% HTTP/1.1\r\n" + host + auth + "\r\n", "GET /api/info HTTP/1.1\r\nno colon here\r\n" + host + auth + "\r\n",
      "GET /api/info HTTP/1.1\r\n" + host + auth + "X: " + std::string(10000, 'y') + "\r\n\r\n",
      "POST /api/source HTTP/1.1\r\n" + host + auth + "Content-Length: 100\r\n\r\n{\"sources\"",
      "POST /api/source HTTP/1.1\r\n" + host + auth + "Content-Length: -1\r\n\r\n{}",
      "POST /api/source HTTP/1.1\r\n" + host + auth + "Content-Length: 99999999999999999999\r\n\r\n{}",
      "POST /api/evaluate HTTP/1.1\r\n" + host + auth + "Transfer-Encoding: chunked\r\n\r\nzz\r\n{}\r\n0\r\n\r\n",
      "GET /api/info HTTP/1.1\r\n" + host + "Authorization: Bearer\r\n\r\n", "\r\n\r\n\r\n", std::string(5000, '\n'),
  };
  for (const std::string& head : heads) expect_answered(head, head.substr(0, 40));
  std::string many_headers = "GET /api/info HTTP/1.1\r\n" + host + auth;
  for (int i = 0; i < 300; ++i) many_headers += "X-" + std::to_string(i) + ": v\r\n";
  expect_answered(many_headers + "\r\n", "300 headers");

  const auto client = view.client();
  auto expect_refused = [&](const httplib::Result& answer, const std::string& what) {
    ++requests;
    ASSERT_TRUE(answer) << what;
    EXPECT_GE(answer->status, 400) << what;
    EXPECT_LT(answer->status, 500) << what << ": " << answer->body;
    EXPECT_TRUE(json::parse(answer->body, nullptr, false).contains("error")) << what;
  };
  for (const std::string& query : std::vector<std::string>{"x=-1&y=3", "x=3", "y=3", "x=abc&y=1", "x=1.5&y=2", "x=99999999999999&y=1", "x=64&y=0", "x=1&y=1&layer=abc",
        "x=1&y=1&layer=-1", "x=1&y=1&layer=99999999999", "x=1&y=1&layer=7", "vertex=abc", "vertex=-3", "vertex=999999999",
        "vertex=1&mesh=nine", "vertex=1&mesh=99", "x=1&y=1&size=0x0", "x=1&y=1&size=axb", "x=1&y=1&size=99999x1",
        "x=1&y=1&frame=-5", "x=1&y=1&frame=1e9", "x=1&y=1&frame=abc", "x=1&y=1&pair=nope", "x=1&y=1&pair=../../etc,passwd",
        "x=1&y=1&pair=,", "x=1&y=1&pair=" + std::string(3000, 'p')}) {
    expect_refused(client->Get("/api/trace?" + query), "trace " + query.substr(0, 60));
  }
  // Bytes that are not UTF-8 come back in messages, spelled as JSON can.
  for (const std::string& query : std::vector<std::string>{"size=0x0", "size=-4x4", "size=4", "frame=x", "pair=a,b",
                                                           "size=64x6%FF", "pair=%C3%28,%FF", "frame=%80"}) {
    expect_refused(client->Get("/api/render?" + query), "render " + query);
    expect_refused(client->Get("/api/frame.png?" + query), "frame " + query);
    expect_refused(client->Get("/api/source?" + query), "source " + query);
    expect_refused(client->Get("/api/check?" + query), "check " + query);
  }
  const std::vector<std::string> bodies = {
      "", "not json", "[]", "{}", "{\"sources\": 5}", "{\"sources\": [5]}", "{\"sources\": [{\"file\": 1}]}",
      "{\"sources\": [{\"file\": \"x\", \"text\": 5}]}", "{\"sources\": [{\"file\": \"nope\", \"text\": \"\"}]}",
      "{\"sources\": [" + std::string(20, '{') + "]}", "{\"sources\": [{}, {}, {}, {}, {}, {}, {}, {}, {}]}",
      "\"just a string\"", "nul", "{\"sources\": [{\"file\": \"a\", \"id\": [1]}]}", std::string(100000, '['),
  };
  for (const std::string& body : bodies) {
    expect_refused(client->Post("/api/source", body, "application/json"), "source body " + body.substr(0, 40));
    expect_refused(client->Post("/api/save", body, "application/json"), "save body " + body.substr(0, 40));
  }
  const std::vector<std::string> evaluations = {
      "5", "[]", "{\"x\": \"a\", \"y\": 1}", "{\"x\": 1.5, \"y\": 1}", "{\"x\": -2, \"y\": 1}", "{\"x\": 99, \"y\": 1}",
      "{\"x\": 1, \"y\": 1, \"stop\": -5}", "{\"x\": 1, \"y\": 1, \"stop\": 1e12}", "{\"x\": 1, \"y\": 1, \"expressions\": 3}",
      "{\"x\": 1, \"y\": 1, \"expressions\": [1]}", "{\"x\": 1, \"y\": 1, \"quad\": 5}",
      "{\"x\": 1, \"y\": 1, \"expressions\": [\"" + std::string(3000, 'a') + "\"]}", "{\"vertex\": 1, \"mesh\": 77}",
      "{\"vertex\": \"a\"}", "{\"x\": 1, \"y\": 1, \"layer\": 50}",
  };
  for (const std::string& body : evaluations) {
    expect_refused(client->Post("/api/evaluate", body, "application/json"), "evaluate " + body.substr(0, 40));
  }
  json many = {{"x", 32}, {"y", 32}, {"expressions", json::array()}};
  for (int i = 0; i < 40; ++i) many["expressions"].push_back("1.0");
  expect_refused(client->Post("/api/evaluate", many.dump(), "application/json"), "40 expressions");
  for (const char* path : {"/api/nothing", "/page/nothing.js", "/files/nothing", "/api/trace/extra"}) {
    expect_refused(client->Get(path), path);
  }
  EXPECT_GT(requests, 300);

  // Garbage the debugger must answer as a message, not a failure.
  const json odd = {{"x", 32}, {"y", 32}, {"expressions", {"))((", "gl_FragColor.wxyz.q", "texture2D(", "1.0 / 0.0", "undefinedName"}},
                    {"quad", "]["}, {"stop", 3}};
  const auto answer = client->Post("/api/evaluate", odd.dump(), "application/json");
  ASSERT_TRUE(answer);
  EXPECT_TRUE(answer->status == 200 || answer->status == 400) << answer->body;

  const auto still = client->Get("/api/info");
  ASSERT_TRUE(still);
  EXPECT_EQ(still->status, 200);
  EXPECT_EQ(client->Get("/api/frame.png")->status, 200);
}

// The glint program: prints its URL with a token, warns for --host, and refuses bad input with exit code 2.
TEST(ViewCommand, PrintsTheUrlAndStopsOnSigterm) {
  int output[2];
  ASSERT_EQ(pipe(output), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    dup2(output[1], 1);
    close(output[0]);
    const std::string glint = std::string(GLINT_BINARY_DIR) + "/glint";
    execl(glint.c_str(), glint.c_str(), "view", "--size", "64x64", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(output[1]);
  std::string printed;
  char buffer[512];
  ssize_t count;
  while (printed.find("Ctrl-C") == std::string::npos && (count = read(output[0], buffer, sizeof buffer)) > 0) {
    printed.append(buffer, static_cast<size_t>(count));
  }
  close(output[0]);
  const size_t at = printed.find("http://127.0.0.1:");
  ASSERT_NE(at, std::string::npos) << printed;
  const int port = std::atoi(printed.c_str() + at + 17);
  const size_t token_at = printed.find("token=", at);
  ASSERT_NE(token_at, std::string::npos);
  const std::string token = printed.substr(token_at + 6, 32);
  EXPECT_EQ(raw_request(port, get_request(port, "/api/info", token)), 200);
  EXPECT_EQ(raw_request(port, get_request(port, "/api/info", "wrong")), 403);
  kill(child, SIGTERM);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);

  const auto missing = run_command(glint_command("view /nonexistent/page.html 2>&1"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("page.html"), std::string::npos);
  // A port this test holds is taken.
  const int held = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(held, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(listen(held, 1), 0);
  socklen_t length = sizeof address;
  getsockname(held, reinterpret_cast<sockaddr*>(&address), &length);
  const auto taken = run_command(glint_command("view --port " + std::to_string(ntohs(address.sin_port)) + " 2>&1"));
  close(held);
  EXPECT_EQ(taken.exit_code, 2);
  EXPECT_NE(taken.output.find("cannot listen"), std::string::npos) << taken.output;
}

TEST(ViewCommand, WarnsWhenListeningBeyondThisMachine) {
  const std::string log = (fs::temp_directory_path() / ("glint-view-host-" + std::to_string(getpid()) + ".log")).string();
  // The server is stopped by timeout once it has printed its warning and URL.
  const auto run = run_command("timeout --preserve-status -s TERM 3 " + glint_command("view --host 0.0.0.0 --size 32x32") + " 2> " + log);
  const std::string warning = read_text(log);
  fs::remove(log);
  EXPECT_NE(warning.find("warning: listening on 0.0.0.0"), std::string::npos) << warning;
  EXPECT_NE(run.output.find("http://127.0.0.1:"), std::string::npos) << run.output;
  EXPECT_EQ(run.exit_code, 0);
}

}  // namespace
