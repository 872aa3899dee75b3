// The browser view's server against synchronous Beast clients: static files and the model over
// HTTP (content types, keep-alive, path escapes rejected, GET/HEAD only), the latest state over
// WebSocket (sent on connect, coalesced, rate-limited, to every client), client counting, bind
// and content errors, and a prompt shutdown with clients still connected. Its limits (issue 14):
// the connection cap under 2,000 idle connections, the HTTP idle and request deadline, a
// WebSocket client that does not read, 431 for an oversized header, symbolic links only inside
// the served tree.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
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

// --- Limits (issue 14) --------------------------------------------------------------------------

// A plain TCP connection to the server that sends what it is told and reads nothing unless told.
class RawConnection {
 public:
  explicit RawConnection(std::uint16_t port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    if (fd_ < 0) throw std::runtime_error("socket() failed");
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
      ::close(fd_);
      throw std::runtime_error("connect() failed");
    }
  }
  ~RawConnection() { ::close(fd_); }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  bool send(const std::string& bytes) {
    return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) ==
           static_cast<ssize_t>(bytes.size());
  }
  /// True when the server has closed (EOF or reset) within `timeout`; data before it is read
  /// and dropped.
  bool closedWithin(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof(buf), 0);
      if (n <= 0) return true;
    }
  }

 private:
  int fd_;
};

// Sets the soft RLIMIT_NOFILE for one test and restores it.
class SoftFdLimit {
 public:
  explicit SoftFdLimit(rlim_t soft) {
    ::getrlimit(RLIMIT_NOFILE, &saved_);
    rlimit lim = saved_;
    lim.rlim_cur = std::min(soft, saved_.rlim_max);
    ok_ = ::setrlimit(RLIMIT_NOFILE, &lim) == 0 && lim.rlim_cur == soft;
  }
  ~SoftFdLimit() { ::setrlimit(RLIMIT_NOFILE, &saved_); }
  SoftFdLimit(const SoftFdLimit&) = delete;
  SoftFdLimit& operator=(const SoftFdLimit&) = delete;
  bool ok() const { return ok_; }

 private:
  rlimit saved_{};
  bool ok_ = false;
};

TEST(WebViewServer, SymbolicLinksAreServedOnlyInsideTheTree) {
  TempSite site;
  const fs::path static_dir = site.staticDir();
  fs::create_symlink(site.root() / "secret.txt", static_dir / "out.txt");  // absolute, out
  fs::create_symlink("..", static_dir / "up");                             // relative, out
  fs::create_symlink(site.root(), static_dir / "outdir");                  // a directory, out
  fs::create_symlink("assets/app.js", static_dir / "in.js");               // relative, in
  fs::create_symlink(static_dir / "assets", static_dir / "indir");         // absolute, in
  // The served directory itself may be reached through a link.
  fs::create_symlink(static_dir, site.root() / "site");
  WebViewContent content = site.content();
  content.static_dir = (site.root() / "site").string();
  WebViewServer server("127.0.0.1", 0, content);
  HttpClient client(server.getPort());
  for (const char* target : {"/out.txt", "/up/secret.txt", "/outdir/secret.txt"}) {
    const auto res = client.get(target);
    EXPECT_EQ(res.result(), http::status::not_found) << target;
    EXPECT_NE(res.body(), "secret") << target;
  }
  EXPECT_EQ(server.getCounters().refused_paths, 3u);
  for (const char* target : {"/in.js", "/indir/app.js", "/assets/app.js"}) {
    const auto res = client.get(target);
    EXPECT_EQ(res.result(), http::status::ok) << target;
    EXPECT_EQ(res.body(), kAppJs) << target;
    EXPECT_EQ(header(res, http::field::content_type), "text/javascript; charset=utf-8") << target;
  }
  EXPECT_EQ(client.get("/").body(), kIndexHtml);
  EXPECT_EQ(server.getCounters().refused_paths, 3u);
}

TEST(WebViewServer, AnOversizedHeaderGets431) {
  TempSite site;
  WebViewServer server("127.0.0.1", 0, site.content());
  const std::uint32_t bound = server.getLimits().max_header_bytes;
  HttpClient client(server.getPort());
  http::response<http::string_body> res;
  // One field larger than the whole bound.
  ASSERT_NO_THROW(res = client.request(http::verb::get, "/?" + std::string(bound, 'a')));
  EXPECT_EQ(res.result(), http::status::request_header_fields_too_large);
  EXPECT_FALSE(res.keep_alive());
  EXPECT_EQ(server.getCounters().oversized_requests, 1u);
  // Within the bound is fine.
  HttpClient fine(server.getPort());
  EXPECT_EQ(fine.get("/?" + std::string(bound / 2, 'a')).result(), http::status::ok);
}

TEST(WebViewServer, ConnectionsOverTheCapAreClosedAtAcceptAndCounted) {
  TempSite site;
  WebViewLimits limits;
  limits.max_connections = 4;
  WebViewServer server("127.0.0.1", 0, site.content(), 60.0, limits);
  constexpr std::size_t kIdle = 10;
  {
    std::vector<std::unique_ptr<RawConnection>> idle;
    for (std::size_t i = 0; i < kIdle; ++i) {
      idle.push_back(std::make_unique<RawConnection>(server.getPort()));
    }
    ASSERT_TRUE(waitFor([&] {
      const WebViewCounters c = server.getCounters();
      return c.open_connections + c.refused_connections == kIdle;
    })) << server.getCounters().open_connections;
    const WebViewCounters c = server.getCounters();
    EXPECT_EQ(c.open_connections, limits.max_connections);
    EXPECT_EQ(c.refused_connections, kIdle - limits.max_connections);
    // WebSocket clients count too: one more is refused.
    EXPECT_ANY_THROW(WsClient ws(server.getPort()));
    EXPECT_EQ(server.getCounters().refused_connections, kIdle - limits.max_connections + 1);
  }
  // The idle ones gone, the server serves again.
  ASSERT_TRUE(waitFor([&] { return server.getCounters().open_connections == 0; }));
  HttpClient client(server.getPort());
  EXPECT_EQ(client.get("/").body(), kIndexHtml);
}

TEST(WebViewServer, TwoThousandIdleConnectionsHoldNoMoreThanTheCap) {
  constexpr std::size_t kIdle = 2000;
  rlimit lim{};
  ASSERT_EQ(::getrlimit(RLIMIT_NOFILE, &lim), 0);
  // This process holds both ends: the clients' 2,000 and the server's cap, plus the test's own.
  const rlim_t needed = kIdle + kMaxWebConnections + 256;
  std::optional<SoftFdLimit> raised;
  if (lim.rlim_cur < needed) {
    raised.emplace(needed);
    if (!raised->ok()) GTEST_SKIP() << "the hard descriptor limit is below " << needed;
  }
  TempSite site;
  WebViewServer server("127.0.0.1", 0, site.content());
  const std::size_t cap = server.getLimits().max_connections;
  EXPECT_EQ(cap, defaultMaxConnections());
  ASSERT_LT(cap, kIdle);
  std::vector<std::unique_ptr<RawConnection>> idle;
  for (std::size_t i = 0; i < kIdle; ++i) {
    idle.push_back(std::make_unique<RawConnection>(server.getPort()));
  }
  ASSERT_TRUE(waitFor(
      [&] {
        const WebViewCounters c = server.getCounters();
        return c.open_connections + c.refused_connections == kIdle;
      },
      10000ms));
  const WebViewCounters c = server.getCounters();
  EXPECT_EQ(c.open_connections, cap);
  EXPECT_EQ(c.refused_connections, kIdle - cap);
  idle.clear();
  ASSERT_TRUE(waitFor([&] { return server.getCounters().open_connections == 0; }));
  HttpClient client(server.getPort());
  EXPECT_EQ(client.get("/").body(), kIndexHtml);
}

TEST(WebViewServer, TheDefaultCapLeavesHalfTheDescriptorsToTheApp) {
  constexpr rlim_t kSoft = 256;
  SoftFdLimit limit(kSoft);
  if (!limit.ok()) GTEST_SKIP() << "cannot set the soft descriptor limit to " << kSoft;
  EXPECT_EQ(defaultMaxConnections(), kSoft / (2 * kFdsPerWebConnection));
  TempSite site;
  WebViewLimits limits;
  limits.max_connections = kSoft / (2 * kFdsPerWebConnection) + 1;
  try {
    WebViewServer server("127.0.0.1", 0, site.content(), 60.0, limits);
    ADD_FAILURE() << "a cap beyond the descriptor budget was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max connections 65 is more than 64"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("ulimit -n"), std::string::npos) << e.what();
  }
}

TEST(WebViewServer, RejectsBadLimitsNamingThem) {
  TempSite site;
  auto message = [&](const WebViewLimits& limits) {
    try {
      WebViewServer server("127.0.0.1", 0, site.content(), 60.0, limits);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  WebViewLimits l;
  l.idle_timeout_s = 0.0;
  EXPECT_NE(message(l).find("idle timeout 0.000000 s must be in (0, 86400] s"), std::string::npos)
      << message(l);
  l = {};
  l.idle_timeout_s = std::nan("");
  EXPECT_NE(message(l).find("idle timeout"), std::string::npos) << message(l);
  l = {};
  l.ws_send_timeout_s = 1e6;
  EXPECT_NE(message(l).find("WebSocket send timeout"), std::string::npos) << message(l);
  l = {};
  l.max_header_bytes = 10;
  EXPECT_NE(message(l).find("request header bound 10 bytes must be in [1024, 1048576]"),
            std::string::npos)
      << message(l);
  l = {};
  l.max_connections = kMaxWebConnections + 1;
  EXPECT_NE(message(l).find("max connections 4097 is more than"), std::string::npos) << message(l);
}

// The deadlines: generous upper bounds, a multiple of the timeout, so that a busy machine cannot
// make them flake; the counters say which mechanism closed the connection.
constexpr double kTestTimeout_s = 0.2;
constexpr auto kCloseBound = std::chrono::milliseconds(static_cast<int>(50 * 1e3 * kTestTimeout_s));

// A server whose HTTP idle timeout is kTestTimeout_s.
struct ShortIdleTimeoutServer {
  static WebViewLimits limits() {
    WebViewLimits l;
    l.idle_timeout_s = kTestTimeout_s;
    return l;
  }
  TempSite site;
  WebViewServer server{"127.0.0.1", 0, site.content(), 60.0, limits()};
};

TEST(WebViewServer, AnIdleConnectionIsClosedAfterTheTimeout) {
  ShortIdleTimeoutServer s;
  WebViewServer& server = s.server;
  RawConnection idle(server.getPort());
  ASSERT_TRUE(waitFor([&] { return server.getCounters().open_connections == 1; }));
  EXPECT_TRUE(idle.closedWithin(kCloseBound));
  // Beast's timer closes the socket first and completes the read with the timeout after, on the
  // server's thread: the client can see the close before the count.
  EXPECT_TRUE(waitFor([&] { return server.getCounters().timed_out_requests >= 1; }));
  EXPECT_EQ(server.getCounters().timed_out_requests, 1u);
  EXPECT_TRUE(waitFor([&] { return server.getCounters().open_connections == 0; }));
}

TEST(WebViewServer, AHeaderTrickledByteByByteIsClosedAfterTheTimeout) {
  ShortIdleTimeoutServer s;
  WebViewServer& server = s.server;
  RawConnection slow(server.getPort());
  ASSERT_TRUE(slow.send("GET / HTTP/1.1\r\n"));
  // A header field every 20 ms, never the blank line: the server must still close at its
  // deadline; the loop is bounded by kCloseBound.
  const auto give_up = std::chrono::steady_clock::now() + kCloseBound;
  bool closed = false;
  while (!closed && std::chrono::steady_clock::now() < give_up) {
    closed = !slow.send("X-a: b\r\n") || slow.closedWithin(20ms);
  }
  EXPECT_TRUE(closed);
  EXPECT_TRUE(waitFor([&] { return server.getCounters().timed_out_requests >= 1; }));
  EXPECT_EQ(server.getCounters().timed_out_requests, 1u);
}

TEST(WebViewServer, AWebSocketClientThatDoesNotReadIsDropped) {
  TempSite site;
  WebViewLimits limits;
  limits.ws_send_timeout_s = kTestTimeout_s;
  WebViewServer server("127.0.0.1", 0, site.content(), 60.0, limits);
  // A client with a small receive buffer that never reads: a state larger than both ends'
  // buffers (Linux caps the send buffer at net.ipv4.tcp_wmem's 4 MiB default max) never
  // completes.
  net::io_context ioc;
  websocket::stream<tcp::socket> ws(ioc);
  ws.next_layer().open(tcp::v4());
  ws.next_layer().set_option(net::socket_base::receive_buffer_size(4096));
  ws.next_layer().connect(loopback(server.getPort()));
  Watchdog watchdog(ws.next_layer().native_handle(), kClientTimeout);
  ws.handshake("127.0.0.1", "/ws");
  ASSERT_TRUE(waitFor([&] { return server.getNumClients() == 1; }));
  server.publish(std::string(32 * 1024 * 1024, 'x'));
  EXPECT_TRUE(waitFor([&] { return server.getNumClients() == 0; }, kCloseBound));
  EXPECT_EQ(server.getCounters().dropped_ws_clients, 1u);
  EXPECT_EQ(server.getNumSent(), 0u);
  // A client that reads is not dropped. The small state is published before it connects, so
  // that it is the latest one whichever comes first: the initial send or the publish.
  server.publish("{\"x\":1}");
  WsClient reader(server.getPort());
  EXPECT_EQ(reader.read(), "{\"x\":1}");
  EXPECT_EQ(server.getCounters().dropped_ws_clients, 1u);
}

}  // namespace
}  // namespace haptictwin
