// The browser view's server against synchronous Beast clients: static files and the model over
// HTTP (content types, keep-alive, path escapes rejected, GET/HEAD only), the latest state over
// WebSocket (sent on connect, coalesced, rate-limited, to every client), client counting, bind
// and content errors, and a prompt shutdown with clients still connected.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "haptictwin/visual/web_view_server.hpp"

namespace haptictwin {
namespace {

namespace fs = std::filesystem;
namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using namespace std::chrono_literals;

constexpr char kIndexHtml[] = "<!doctype html><title>twin</title><script src=assets/app.js>";
constexpr char kAppJs[] = "console.log('twin');\n";
constexpr char kModelJson[] = R"({"links":[{"name":"base"}]})";

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A fresh directory holding static/index.html, static/assets/app.js and, beside static/, a
// secret.txt that no request may reach.
class TempSite {
 public:
  TempSite() {
    static std::atomic<int> counter{0};
    root_ = fs::temp_directory_path() /
            ("ht_web_view_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(root_ / "static" / "assets");
    writeFile(root_ / "static" / "index.html", kIndexHtml);
    writeFile(root_ / "static" / "assets" / "app.js", kAppJs);
    writeFile(root_ / "secret.txt", "secret");
  }
  ~TempSite() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  TempSite(const TempSite&) = delete;
  TempSite& operator=(const TempSite&) = delete;

  std::string staticDir() const { return (root_ / "static").string(); }
  const fs::path& root() const { return root_; }

  WebViewContent content() const {
    WebViewContent c;
    c.static_dir = staticDir();
    c.model_json = kModelJson;
    c.model_glb = {'g', 'l', 'T', 'F', 2, 0, 0, 0, 0x00, 0xFF, 0x7F, 0x80, 0x0A, 0x0D};
    return c;
  }

 private:
  fs::path root_;
};

// Shuts a socket down if the test has not finished with it in time, so that a blocking
// synchronous read fails instead of hanging the test.
class Watchdog {
 public:
  Watchdog(int fd, std::chrono::milliseconds timeout)
      : thread_([this, fd, timeout] {
          std::unique_lock<std::mutex> lock(mutex_);
          if (!cv_.wait_for(lock, timeout, [this] { return done_; })) ::shutdown(fd, SHUT_RDWR);
        }) {}
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;
};

constexpr auto kClientTimeout = 10s;

tcp::endpoint loopback(std::uint16_t port) {
  return tcp::endpoint(net::ip::address_v4::loopback(), port);
}

// One keep-alive HTTP/1.1 connection.
class HttpClient {
 public:
  explicit HttpClient(std::uint16_t port) : socket_(ioc_) {
    socket_.connect(loopback(port));
    watchdog_.emplace(socket_.native_handle(), kClientTimeout);
  }

  http::response<http::string_body> request(http::verb method, const std::string& target,
                                            const std::string& body = "") {
    http::request<http::string_body> req{method, target, 11};
    req.set(http::field::host, "127.0.0.1");
    req.keep_alive(true);
    if (!body.empty()) {
      req.body() = body;
      req.prepare_payload();
    }
    http::write(socket_, req);
    http::response_parser<http::string_body> parser;
    parser.body_limit(16 * 1024 * 1024);
    if (method == http::verb::head) parser.skip(true);
    http::read(socket_, buffer_, parser);
    return parser.release();
  }
  http::response<http::string_body> get(const std::string& target) {
    return request(http::verb::get, target);
  }

 private:
  net::io_context ioc_;
  tcp::socket socket_;
  beast::flat_buffer buffer_;
  std::optional<Watchdog> watchdog_;  // destroyed first
};

class WsClient {
 public:
  explicit WsClient(std::uint16_t port) : ws_(ioc_) {
    ws_.next_layer().connect(loopback(port));
    watchdog_.emplace(ws_.next_layer().native_handle(), kClientTimeout);
    ws_.handshake("127.0.0.1:" + std::to_string(port), "/ws");
  }
  std::string read() {
    beast::flat_buffer buffer;
    ws_.read(buffer);
    EXPECT_TRUE(ws_.got_text());
    return beast::buffers_to_string(buffer.data());
  }
  void close() { ws_.close(websocket::close_code::normal); }

 private:
  net::io_context ioc_;
  websocket::stream<tcp::socket> ws_;
  std::optional<Watchdog> watchdog_;  // destroyed first
};

bool waitFor(const std::function<bool()>& condition, std::chrono::milliseconds timeout = 3000ms) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

std::string header(const http::response<http::string_body>& res, http::field field) {
  const auto it = res.find(field);
  return it == res.end() ? std::string() : std::string(it->value());
}

TEST(WebViewServer, ServesIndexAndAssetsOnOneConnection) {
  TempSite site;
  WebViewServer server("127.0.0.1", 0, site.content());
  ASSERT_NE(server.getPort(), 0);
  HttpClient client(server.getPort());

  auto res = client.get("/");
  EXPECT_EQ(res.result(), http::status::ok);
  EXPECT_EQ(res.body(), kIndexHtml);
  EXPECT_EQ(header(res, http::field::content_type).rfind("text/html", 0), 0u);
  EXPECT_EQ(header(res, http::field::cache_control), "no-cache");
  EXPECT_TRUE(res.keep_alive());

  res = client.get("/assets/app.js");
  EXPECT_EQ(res.result(), http::status::ok);
  EXPECT_EQ(res.body(), kAppJs);
  EXPECT_NE(header(res, http::field::content_type).find("javascript"), std::string::npos);

  res = client.get("/index.html");
  EXPECT_EQ(res.body(), kIndexHtml);
  res = client.get("/assets/app.js?v=3#top");  // the query string is ignored
  EXPECT_EQ(res.body(), kAppJs);
  res = client.get("/assets/%61pp.js");  // %xx is decoded
  EXPECT_EQ(res.body(), kAppJs);
  res = client.get("/assets/");  // a directory without index.html
  EXPECT_EQ(res.result(), http::status::not_found);

  res = client.request(http::verb::head, "/");
  EXPECT_EQ(res.result(), http::status::ok);
  EXPECT_EQ(header(res, http::field::content_length), std::to_string(sizeof(kIndexHtml) - 1));
  EXPECT_TRUE(res.body().empty());
  res = client.get("/assets/app.js");  // still in sync after HEAD
  EXPECT_EQ(res.body(), kAppJs);
}

TEST(WebViewServer, ServesTheModelByteExact) {
  TempSite site;
  const WebViewContent content = site.content();
  WebViewServer server("127.0.0.1", 0, content);
  HttpClient client(server.getPort());

  auto res = client.get("/api/model");
  EXPECT_EQ(res.result(), http::status::ok);
  EXPECT_EQ(res.body(), kModelJson);
  EXPECT_EQ(header(res, http::field::content_type), "application/json");

  res = client.get("/api/model.glb");
  EXPECT_EQ(res.result(), http::status::ok);
  EXPECT_EQ(header(res, http::field::content_type), "model/gltf-binary");
  const std::vector<std::uint8_t> bytes(res.body().begin(), res.body().end());
  EXPECT_EQ(bytes, content.model_glb);

  res = client.request(http::verb::head, "/api/model.glb");
  EXPECT_EQ(res.result(), http::status::ok);
  EXPECT_EQ(header(res, http::field::content_length), std::to_string(content.model_glb.size()));
}

TEST(WebViewServer, UnknownPathsAre404) {
  TempSite site;
  WebViewServer server("127.0.0.1", 0, site.content());
  HttpClient client(server.getPort());
  for (const char* target : {"/missing.js", "/assets/missing.css", "/api/nothing", "//x"}) {
    const auto res = client.get(target);
    EXPECT_EQ(res.result(), http::status::not_found) << target;
    EXPECT_FALSE(res.body().empty()) << target;
  }
}

TEST(WebViewServer, RejectsPathEscapes) {
  TempSite site;
  WebViewServer server("127.0.0.1", 0, site.content());
  const std::vector<std::string> targets = {
      "/../etc/passwd",
      "/../secret.txt",
      "/assets/../../secret.txt",
      "/%2e%2e/secret.txt",
      "/%2E%2E/%2e%2e/etc/passwd",
      "/assets/..%2f..%2fsecret.txt",
      "/%2e%2e%2fsecret.txt",
      "/..\\secret.txt",
      "/%00index.html",
      "/%zz",
      "/%2",
      "http://127.0.0.1/secret.txt",
  };
  for (const std::string& target : targets) {
    HttpClient client(server.getPort());
    const auto res = client.get(target);
    EXPECT_NE(res.result(), http::status::ok) << target;
    EXPECT_NE(res.body(), "secret") << target;
  }
  // A harmless "." segment is fine.
  HttpClient client(server.getPort());
  EXPECT_EQ(client.get("/./assets/./app.js").body(), kAppJs);
}

TEST(WebViewServer, OnlyGetAndHeadAreAllowed) {
  TempSite site;
  WebViewServer server("127.0.0.1", 0, site.content());
  HttpClient client(server.getPort());
  auto res = client.request(http::verb::post, "/", "{\"x\":1}");
  EXPECT_EQ(res.result(), http::status::method_not_allowed);
  EXPECT_EQ(header(res, http::field::allow), "GET, HEAD");
  res = client.request(http::verb::put, "/api/model", "x");
  EXPECT_EQ(res.result(), http::status::method_not_allowed);
  res = client.request(http::verb::delete_, "/index.html");
  EXPECT_EQ(res.result(), http::status::method_not_allowed);
  EXPECT_EQ(client.get("/").body(), kIndexHtml);  // the connection is still usable
}

TEST(WebViewServer, WebSocketGetsTheLatestStateOnConnectThenNewOnes) {
  TempSite site;
  WebViewServer server("127.0.0.1", 0, site.content());
  server.publish("{\"seq\":1}");
  server.publish("{\"seq\":2}");
  WsClient client(server.getPort());
  EXPECT_EQ(client.read(), "{\"seq\":2}");
  server.publish("{\"seq\":3}");
  EXPECT_EQ(client.read(), "{\"seq\":3}");
  // Counted once the server sees the write complete, which may be after the client has read.
  EXPECT_TRUE(waitFor([&] { return server.getNumSent() == 2; }));
  EXPECT_EQ(server.getNumClients(), 1u);
}

TEST(WebViewServer, ABurstOfStatesIsCoalescedToTheLatest) {
  TempSite site;
  WebViewServer server("127.0.0.1", 0, site.content(), 20.0);
  WsClient client(server.getPort());
  ASSERT_TRUE(waitFor([&] { return server.getNumClients() == 1; }));
  const std::string last = "{\"seq\":999}";
  for (int i = 0; i < 1000; ++i) server.publish("{\"seq\":" + std::to_string(i) + "}");
  int received = 0;
  std::string message;
  while (message != last) {
    message = client.read();
    ++received;
  }
  EXPECT_LE(received, 5);
  // Nothing else is on its way.
  std::this_thread::sleep_for(150ms);
  EXPECT_EQ(server.getNumSent(), static_cast<std::uint64_t>(received));
}

TEST(WebViewServer, EachClientGetsAtMostMaxRatePerSecond) {
  TempSite site;
  WebViewServer server("127.0.0.1", 0, site.content(), 20.0);
  WsClient client(server.getPort());
  ASSERT_TRUE(waitFor([&] { return server.getNumClients() == 1; }));

  std::thread publisher([&server] {
    const auto end = std::chrono::steady_clock::now() + 1500ms;
    for (int i = 0; std::chrono::steady_clock::now() < end; ++i) {
      server.publish("{\"seq\":" + std::to_string(i) + "}");
      std::this_thread::sleep_for(1ms);
    }
    server.publish("end");
  });
  std::vector<std::chrono::steady_clock::time_point> arrivals;
  std::string message;
  while (message != "end") {
    message = client.read();
    arrivals.push_back(std::chrono::steady_clock::now());
  }
  publisher.join();

  ASSERT_GE(arrivals.size(), 2u);
  const auto window_begin = arrivals.front() + 200ms;
  const auto window_end = window_begin + 1s;
  int in_window = 0;
  for (const auto& t : arrivals) in_window += (t >= window_begin && t < window_end) ? 1 : 0;
  EXPECT_LE(in_window, 25);
  EXPECT_GE(in_window, 10);  // and it does stream at about that rate
  EXPECT_LE(arrivals.size(), 40u);
}

TEST(WebViewServer, EveryClientReceivesAndIsCounted) {
  TempSite site;
  WebViewServer server("127.0.0.1", 0, site.content());
  EXPECT_EQ(server.getNumClients(), 0u);
  auto a = std::make_unique<WsClient>(server.getPort());
  auto b = std::make_unique<WsClient>(server.getPort());
  ASSERT_TRUE(waitFor([&] { return server.getNumClients() == 2; }));
  server.publish("{\"both\":true}");
  EXPECT_EQ(a->read(), "{\"both\":true}");
  EXPECT_EQ(b->read(), "{\"both\":true}");

  a->close();
  EXPECT_TRUE(waitFor([&] { return server.getNumClients() == 1; }));
  b.reset();  // vanishes without a close handshake
  EXPECT_TRUE(waitFor([&] { return server.getNumClients() == 0; }));
  a.reset();
  server.publish("{\"nobody\":true}");  // no client left: fine
  EXPECT_EQ(server.getNumClients(), 0u);
}

TEST(WebViewServer, AnAddressInUseThrowsNamingIt) {
  TempSite site;
  WebViewServer first("127.0.0.1", 0, site.content());
  const std::string port = std::to_string(first.getPort());
  try {
    WebViewServer second("127.0.0.1", first.getPort(), site.content());
    FAIL() << "binding a port in use did not throw";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot serve the web view on 127.0.0.1:" + port + ": "), std::string::npos)
        << what;
  }
  // The first one is unharmed.
  HttpClient client(first.getPort());
  EXPECT_EQ(client.get("/").result(), http::status::ok);
}

TEST(WebViewServer, AnUnresolvableAddressThrowsNamingIt) {
  TempSite site;
  try {
    WebViewServer server("not an address", 0, site.content());
    FAIL() << "did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot serve the web view on not an address:0"),
              std::string::npos)
        << e.what();
  }
}

TEST(WebViewServer, AStaticDirWithoutIndexThrowsNamingIt) {
  TempSite site;
  fs::remove(fs::path(site.staticDir()) / "index.html");
  try {
    WebViewServer server("127.0.0.1", 0, site.content());
    FAIL() << "did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(site.staticDir()), std::string::npos) << e.what();
  }
}

TEST(WebViewServer, RejectsABadRate) {
  TempSite site;
  EXPECT_THROW(WebViewServer("127.0.0.1", 0, site.content(), 0.0), std::invalid_argument);
  EXPECT_THROW(WebViewServer("127.0.0.1", 0, site.content(), -1.0), std::invalid_argument);
}

TEST(WebViewServer, ReportsItsUrl) {
  TempSite site;
  WebViewServer local("127.0.0.1", 0, site.content());
  EXPECT_EQ(local.getUrl(), "http://127.0.0.1:" + std::to_string(local.getPort()) + "/");
  WebViewServer any("0.0.0.0", 0, site.content());
  EXPECT_EQ(any.getUrl(), "http://127.0.0.1:" + std::to_string(any.getPort()) + "/");
  HttpClient client(any.getPort());
  EXPECT_EQ(client.get("/").result(), http::status::ok);
}

TEST(WebViewServer, StopIsIdempotentAndEndsConnections) {
  TempSite site;
  WebViewServer server("127.0.0.1", 0, site.content());
  WsClient ws(server.getPort());
  server.publish("a");
  EXPECT_EQ(ws.read(), "a");
  server.stop();
  server.stop();
  EXPECT_EQ(server.getNumClients(), 0u);
  server.publish("b");  // ignored
  EXPECT_ANY_THROW(ws.read());
}

TEST(WebViewServer, DestructorWithConnectedClientsReturnsPromptly) {
  TempSite site;
  auto server = std::make_unique<WebViewServer>("127.0.0.1", 0, site.content());
  WsClient a(server->getPort());
  WsClient b(server->getPort());
  HttpClient http_client(server->getPort());
  EXPECT_EQ(http_client.get("/").result(), http::status::ok);  // an idle keep-alive connection
  ASSERT_TRUE(waitFor([&] { return server->getNumClients() == 2; }));
  server->publish("{\"x\":1}");
  EXPECT_EQ(a.read(), "{\"x\":1}");
  // b has a message pending that it never reads.
  const auto start = std::chrono::steady_clock::now();
  server.reset();
  EXPECT_LT(std::chrono::steady_clock::now() - start, 1s);
  EXPECT_ANY_THROW(a.read());
  EXPECT_ANY_THROW(http_client.get("/"));
}

}  // namespace
}  // namespace haptictwin
