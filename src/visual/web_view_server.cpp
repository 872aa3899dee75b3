#include "haptictwin/visual/web_view_server.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <tuple>
#include <unordered_set>
#include <utility>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/optional.hpp>

namespace haptictwin {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using Request = http::request<http::string_body>;

constexpr char kServerName[] = "HapticTwin";
constexpr auto kWsHandshakeTimeout = std::chrono::seconds(10);
// No data from a WebSocket client for this long: ping it; another period without: drop it.
constexpr auto kWsIdleTimeout = std::chrono::seconds(20);
constexpr auto kAcceptRetryDelay = std::chrono::milliseconds(100);
constexpr std::uint64_t kMaxRequestBodyBytes = 64 * 1024;
constexpr std::size_t kMaxClientMessageBytes = 64 * 1024;
constexpr double kMaxSendIntervalS = 3600.0;
// WebViewLimits' bounds (docs/limits.md, "Web view server").
constexpr std::uint32_t kMinHeaderBytes = 1024;
constexpr std::uint32_t kMaxHeaderBytes = 1024 * 1024;
constexpr std::size_t kMaxDefaultConnections = 256;
// Bytes read and dropped per read while a refused request's remainder drains.
constexpr std::size_t kDrainChunkBytes = 4096;

Clock::duration toDuration(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// The soft RLIMIT_NOFILE (descriptors); a generous stand-in when unlimited or unknown.
std::size_t descriptorBudget() {
  rlimit lim{};
  if (::getrlimit(RLIMIT_NOFILE, &lim) != 0 || lim.rlim_cur == RLIM_INFINITY) return 1 << 20;
  return static_cast<std::size_t>(lim.rlim_cur);
}

// The most connections the descriptor budget allows: half of it, kFdsPerWebConnection each.
std::size_t budgetedConnections() {
  return descriptorBudget() / (2 * kFdsPerWebConnection);
}

// ---------------------------------------------------------------------------------------------
// Request targets and files.

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The URL-decoded path of an origin-form request target, without query string and fragment.
// False for a target that is not "/...", a malformed %xx escape, or an encoded NUL.
bool decodeTargetPath(std::string_view target, std::string& path) {
  target = target.substr(0, target.find_first_of("?#"));
  if (target.empty() || target.front() != '/') return false;
  path.clear();
  path.reserve(target.size());
  for (std::size_t i = 0; i < target.size(); ++i) {
    char c = target[i];
    if (c == '%') {
      if (i + 2 >= target.size()) return false;
      const int hi = hexValue(target[i + 1]);
      const int lo = hexValue(target[i + 2]);
      if (hi < 0 || lo < 0) return false;
      c = static_cast<char>(hi * 16 + lo);
      i += 2;
    }
    if (c == '\0') return false;
    path.push_back(c);
  }
  return true;
}

// Maps a decoded request path to a file under root. False when a segment is ".." (or holds a
// backslash), so that no request leaves root; empty and "." segments are skipped.
bool mapToStaticFile(const std::filesystem::path& root, std::string_view path,
                     std::filesystem::path& file) {
  file = root;
  std::size_t begin = 0;
  while (begin <= path.size()) {
    std::size_t end = path.find('/', begin);
    if (end == std::string_view::npos) end = path.size();
    const std::string_view segment = path.substr(begin, end - begin);
    if (segment == "..") return false;
    if (segment.find('\\') != std::string_view::npos) return false;
    if (!segment.empty() && segment != ".") file /= std::string(segment);
    begin = end + 1;
  }
  return true;
}

// True when `real` (a canonical path) is `root` (canonical) or lies below it, compared by
// whole components ("/srv/web2" is not inside "/srv/web").
bool isInside(const std::filesystem::path& real, const std::filesystem::path& root) {
  auto r = root.begin();
  for (auto p = real.begin(); r != root.end(); ++r, ++p) {
    if (p == real.end() || *p != *r) return false;
  }
  return true;
}

const char* mimeType(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".glb") return "model/gltf-binary";
  if (ext == ".gltf") return "model/gltf+json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".ico") return "image/vnd.microsoft.icon";
  if (ext == ".wasm") return "application/wasm";
  if (ext == ".txt") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

// ---------------------------------------------------------------------------------------------
// Connections. Everything below runs on the server thread (one io_context, one thread), so
// sessions need no strands; only the latest state and the counters are shared with callers.

struct ServerCore;

class Connection {
 public:
  virtual ~Connection() = default;
  /// Ends the connection now (server stop).
  virtual void shutdown() = 0;
};

class HttpSession : public Connection, public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(ServerCore& core, tcp::socket socket);
  ~HttpSession() override;
  void start() { read(); }
  void shutdown() override;

 private:
  void read();
  void onRead(beast::error_code ec, std::size_t bytes);
  void handle(const Request& req);
  void sendText(const Request& req, http::status status, std::string body,
                http::field extra_field = http::field::unknown, const char* extra_value = "");
  void sendBytes(const Request& req, const char* data, std::size_t size, const char* content_type);
  void sendFile(const Request& req, const std::filesystem::path& file);
  /// Answers a request the parser refused (431, 413) and closes after draining.
  void refuseRequest(http::status status, const char* why);
  template <class Body>
  void send(http::response<Body>&& res);
  void onWrite(bool close, beast::error_code ec);
  /// Ends the sending side, then reads and drops what the client still sends until it closes
  /// or the idle timeout: closing with unread data would reset the connection, and the client
  /// could lose the response (a 431 among them) before reading it.
  void closeSend();
  void drain();

  ServerCore& core_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  boost::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<void> response_;  // the response being written
  std::array<char, kDrainChunkBytes> drain_buffer_{};
};

class WsSession : public Connection, public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(ServerCore& core, tcp::socket socket);
  ~WsSession() override;
  void start(const Request& upgrade);
  void shutdown() override { finish(); }
  /// Sends the latest state if it is new to this client, no write is in flight and the rate
  /// limit allows; otherwise arms the rate timer (or waits for the write to complete).
  void maybeSend();

 private:
  void onAccept(beast::error_code ec);
  void read();
  void onRead(beast::error_code ec, std::size_t bytes);
  void onWrite(beast::error_code ec, std::size_t bytes);
  void onTimer(beast::error_code ec);
  void onSendDeadline(std::uint64_t write, beast::error_code ec);
  /// The connection is over: uncounts it, stops sending, closes the socket. Idempotent.
  void finish();

  ServerCore& core_;
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer in_;
  asio::steady_timer timer_;
  asio::steady_timer send_deadline_;        // WebViewLimits::ws_send_timeout_s per message
  std::uint64_t writes_ = 0;                // writes started: tells a stale deadline apart
  std::shared_ptr<const std::string> out_;  // the message being written
  std::uint64_t sent_version_ = 0;
  Clock::time_point next_send_ = Clock::time_point::min();
  bool open_ = false;  // handshake done and counted, not finished
  bool finished_ = false;
  bool writing_ = false;
  bool timer_armed_ = false;
};

struct ServerCore {
  ServerCore(WebViewContent c, Clock::duration interval, const WebViewLimits& l)
      : content(std::move(c)),
        static_root(std::filesystem::canonical(content.static_dir)),
        min_interval(interval),
        limits(l),
        idle_timeout(toDuration(l.idle_timeout_s)),
        ws_send_timeout(toDuration(l.ws_send_timeout_s)) {}

  void startAccept();
  void onAccept(beast::error_code ec, tcp::socket socket);
  void notifyClients();
  void shutdownAll();

  // Immutable after construction.
  const WebViewContent content;
  const std::filesystem::path static_root;  // canonical: every symbolic link resolved
  const Clock::duration min_interval;
  const WebViewLimits limits;  // max_connections resolved
  const Clock::duration idle_timeout, ws_send_timeout;

  // Shared with publish() (any thread).
  std::mutex state_mutex;
  std::shared_ptr<const std::string> latest;  // guarded by state_mutex
  std::uint64_t version = 0;                  // guarded by state_mutex; 0: nothing published
  std::atomic<bool> notify_pending{false};
  std::atomic<bool> accepting_states{true};
  std::atomic<std::size_t> num_clients{0};
  std::atomic<std::uint64_t> num_sent{0};
  std::atomic<std::size_t> num_open{0};
  std::atomic<std::uint64_t> num_refused_connections{0};
  std::atomic<std::uint64_t> num_timed_out{0};
  std::atomic<std::uint64_t> num_dropped_ws{0};
  std::atomic<std::uint64_t> num_oversized{0};
  std::atomic<std::uint64_t> num_refused_paths{0};

  // Server thread only. Declared before the io_context: sessions still owned by pending
  // handlers unregister themselves when the io_context destroys those handlers.
  bool stopping = false;
  std::unordered_set<Connection*> connections;
  std::unordered_set<WsSession*> ws_sessions;

  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  asio::steady_timer accept_retry{ioc};
};

// --- HttpSession ------------------------------------------------------------------------------

HttpSession::HttpSession(ServerCore& core, tcp::socket socket)
    : core_(core), stream_(std::move(socket)) {
  core_.connections.insert(this);
  core_.num_open.store(core_.connections.size());
}

HttpSession::~HttpSession() {
  core_.connections.erase(this);
  core_.num_open.store(core_.connections.size());
}

void HttpSession::shutdown() {
  beast::error_code ignored;
  stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
  stream_.close();
}

void HttpSession::read() {
  parser_.emplace();
  parser_->header_limit(core_.limits.max_header_bytes);
  parser_->body_limit(kMaxRequestBodyBytes);
  // One deadline for the whole request: silence and a trickled header end alike.
  stream_.expires_after(core_.idle_timeout);
  http::async_read(stream_, buffer_, *parser_,
                   beast::bind_front_handler(&HttpSession::onRead, shared_from_this()));
}

void HttpSession::onRead(beast::error_code ec, std::size_t /*bytes*/) {
  if (ec == http::error::end_of_stream) {
    closeSend();
    return;
  }
  if (core_.stopping) return;
  if (ec == http::error::header_limit) {
    refuseRequest(http::status::request_header_fields_too_large,
                  "request header fields too large\n");
    return;
  }
  if (ec == http::error::body_limit) {
    refuseRequest(http::status::payload_too_large, "request body too large\n");
    return;
  }
  if (ec == beast::error::timeout) core_.num_timed_out.fetch_add(1);
  // Timeout, reset, malformed request: the connection just ends.
  if (ec) return;
  const Request req = parser_->release();
  if (websocket::is_upgrade(req)) {
    std::string path;
    const auto target = req.target();
    if (decodeTargetPath(std::string_view(target.data(), target.size()), path) && path == "/ws") {
      std::make_shared<WsSession>(core_, stream_.release_socket())->start(req);
      return;
    }
  }
  handle(req);
}

void HttpSession::handle(const Request& req) {
  if (req.method() != http::verb::get && req.method() != http::verb::head) {
    sendText(req, http::status::method_not_allowed, "only GET and HEAD are supported\n",
             http::field::allow, "GET, HEAD");
    return;
  }
  std::string path;
  const auto target = req.target();
  if (!decodeTargetPath(std::string_view(target.data(), target.size()), path)) {
    sendText(req, http::status::bad_request, "bad request target\n");
    return;
  }
  const WebViewContent& content = core_.content;
  if (path == "/api/model") {
    sendBytes(req, content.model_json.data(), content.model_json.size(), "application/json");
    return;
  }
  if (path == "/api/model.glb") {
    sendBytes(req, reinterpret_cast<const char*>(content.model_glb.data()),
              content.model_glb.size(), "model/gltf-binary");
    return;
  }
  if (path == "/ws") {
    sendText(req, http::status::upgrade_required, "this is the WebSocket endpoint\n",
             http::field::upgrade, "websocket");
    return;
  }
  std::filesystem::path file;
  if (!mapToStaticFile(core_.static_root, path, file)) {
    sendText(req, http::status::bad_request, "bad request path\n");
    return;
  }
  sendFile(req, file);
}

template <class Body>
void setHeaders(http::response<Body>& res, const Request& req, const char* content_type,
                bool no_cache) {
  res.set(http::field::server, kServerName);
  res.set(http::field::content_type, content_type);
  res.set("X-Content-Type-Options", "nosniff");
  if (no_cache) res.set(http::field::cache_control, "no-cache");
  res.keep_alive(req.keep_alive());
}

void HttpSession::sendText(const Request& req, http::status status, std::string body,
                           http::field extra_field, const char* extra_value) {
  http::response<http::string_body> res{status, req.version()};
  setHeaders(res, req, "text/plain; charset=utf-8", false);
  if (extra_field != http::field::unknown) res.set(extra_field, extra_value);
  const std::size_t size = body.size();
  if (req.method() != http::verb::head) res.body() = std::move(body);
  res.content_length(size);
  send(std::move(res));
}

void HttpSession::sendBytes(const Request& req, const char* data, std::size_t size,
                            const char* content_type) {
  // The content outlives every session, so the body refers to it instead of copying it.
  http::response<http::span_body<const char>> res{http::status::ok, req.version()};
  setHeaders(res, req, content_type, true);
  if (req.method() != http::verb::head) res.body() = beast::span<const char>(data, size);
  res.content_length(size);
  send(std::move(res));
}

void HttpSession::sendFile(const Request& req, const std::filesystem::path& path) {
  // Served only if its real path (every symbolic link resolved) is inside the real static_dir:
  // a link in the tree may point anywhere in it, never out of it.
  std::error_code fs_ec;
  std::filesystem::path file = std::filesystem::canonical(path, fs_ec);
  if (!fs_ec && isInside(file, core_.static_root) && std::filesystem::is_directory(file, fs_ec)) {
    file = std::filesystem::canonical(file / "index.html", fs_ec);
  }
  if (fs_ec) {
    sendText(req, http::status::not_found, "not found\n");
    return;
  }
  if (!isInside(file, core_.static_root)) {
    core_.num_refused_paths.fetch_add(1);
    sendText(req, http::status::not_found, "not found\n");
    return;
  }
  // O_NONBLOCK: opening a FIFO must not block the server thread; O_NOFOLLOW: the last component
  // must still be what was checked.
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    if (fd >= 0) ::close(fd);
    sendText(req, http::status::not_found, "not found\n");
    return;
  }
  // A directory on the way swapped for a link since the check would have been followed: the
  // opened file's own path must still be inside (fails closed without /proc).
  const std::filesystem::path opened =
      std::filesystem::read_symlink("/proc/self/fd/" + std::to_string(fd), fs_ec);
  if (fs_ec || !isInside(opened, core_.static_root)) {
    ::close(fd);
    core_.num_refused_paths.fetch_add(1);
    sendText(req, http::status::not_found, "not found\n");
    return;
  }
  beast::file beast_file;
  beast_file.native_handle(fd);  // owns fd from here
  http::file_body::value_type body;
  beast::error_code ec;
  body.reset(std::move(beast_file), ec);
  if (ec) {
    sendText(req, http::status::not_found, "not found\n");
    return;
  }
  const std::uint64_t size = body.size();
  const char* type = mimeType(file);
  const bool no_cache = file.filename() == "index.html";
  if (req.method() == http::verb::head) {
    http::response<http::empty_body> res{http::status::ok, req.version()};
    setHeaders(res, req, type, no_cache);
    res.content_length(size);
    send(std::move(res));
    return;
  }
  http::response<http::file_body> res{std::piecewise_construct, std::make_tuple(std::move(body)),
                                      std::make_tuple(http::status::ok, req.version())};
  setHeaders(res, req, type, no_cache);
  res.content_length(size);
  send(std::move(res));
}

void HttpSession::refuseRequest(http::status status, const char* why) {
  core_.num_oversized.fetch_add(1);
  Request req{http::verb::get, "/", 11};
  req.keep_alive(false);
  sendText(req, status, why);
}

template <class Body>
void HttpSession::send(http::response<Body>&& res) {
  auto response = std::make_shared<http::response<Body>>(std::move(res));
  const bool close = response->need_eof();
  response_ = response;
  stream_.expires_after(core_.idle_timeout);
  http::async_write(stream_, *response,
                    [self = shared_from_this(), close](beast::error_code ec, std::size_t) {
                      self->onWrite(close, ec);
                    });
}

void HttpSession::onWrite(bool close, beast::error_code ec) {
  response_.reset();
  if (ec == beast::error::timeout) core_.num_timed_out.fetch_add(1);
  if (ec || core_.stopping) return;
  if (close) {
    closeSend();
    return;
  }
  read();
}

void HttpSession::closeSend() {
  beast::error_code ignored;
  stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
  stream_.expires_after(core_.idle_timeout);
  drain();
}

void HttpSession::drain() {
  stream_.async_read_some(asio::buffer(drain_buffer_),
                          [self = shared_from_this()](beast::error_code ec, std::size_t) {
                            if (!ec && !self->core_.stopping) self->drain();
                          });
}

// --- WsSession --------------------------------------------------------------------------------

WsSession::WsSession(ServerCore& core, tcp::socket socket)
    : core_(core), ws_(std::move(socket)), timer_(core.ioc), send_deadline_(core.ioc) {
  core_.connections.insert(this);
  core_.num_open.store(core_.connections.size());
}

WsSession::~WsSession() {
  if (open_) {
    core_.ws_sessions.erase(this);
    core_.num_clients.fetch_sub(1);
  }
  core_.connections.erase(this);
  core_.num_open.store(core_.connections.size());
}

void WsSession::start(const Request& upgrade) {
  // The WebSocket stream has its own timeouts; the TCP stream's must be off.
  beast::get_lowest_layer(ws_).expires_never();
  websocket::stream_base::timeout timeouts{};
  timeouts.handshake_timeout = kWsHandshakeTimeout;
  timeouts.idle_timeout = kWsIdleTimeout;
  timeouts.keep_alive_pings = true;
  ws_.set_option(timeouts);
  ws_.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& res) { res.set(http::field::server, kServerName); }));
  ws_.read_message_max(kMaxClientMessageBytes);
  ws_.text(true);
  ws_.async_accept(upgrade, beast::bind_front_handler(&WsSession::onAccept, shared_from_this()));
}

void WsSession::onAccept(beast::error_code ec) {
  if (ec || finished_ || core_.stopping) {
    finish();
    return;
  }
  open_ = true;
  core_.ws_sessions.insert(this);
  core_.num_clients.fetch_add(1);
  read();
  maybeSend();
}

void WsSession::read() {
  ws_.async_read(in_, beast::bind_front_handler(&WsSession::onRead, shared_from_this()));
}

void WsSession::onRead(beast::error_code ec, std::size_t /*bytes*/) {
  // Closed by the client (the close handshake is done by then), reset, idle timeout, stop.
  if (ec || finished_) {
    finish();
    return;
  }
  in_.consume(in_.size());  // client messages are ignored
  read();
}

void WsSession::maybeSend() {
  if (!open_ || writing_ || timer_armed_) return;
  std::shared_ptr<const std::string> state;
  std::uint64_t version = 0;
  {
    std::lock_guard<std::mutex> lock(core_.state_mutex);
    state = core_.latest;
    version = core_.version;
  }
  if (!state || version == sent_version_) return;
  const Clock::time_point now = Clock::now();
  if (now < next_send_) {
    timer_armed_ = true;
    timer_.expires_at(next_send_);
    timer_.async_wait(beast::bind_front_handler(&WsSession::onTimer, shared_from_this()));
    return;
  }
  next_send_ = now + core_.min_interval;
  sent_version_ = version;
  out_ = std::move(state);
  writing_ = true;
  send_deadline_.expires_after(core_.ws_send_timeout);
  send_deadline_.async_wait(
      beast::bind_front_handler(&WsSession::onSendDeadline, shared_from_this(), ++writes_));
  ws_.async_write(asio::buffer(*out_),
                  beast::bind_front_handler(&WsSession::onWrite, shared_from_this()));
}

void WsSession::onWrite(beast::error_code ec, std::size_t /*bytes*/) {
  writing_ = false;
  send_deadline_.cancel();
  out_.reset();
  if (ec) {
    finish();
    return;
  }
  core_.num_sent.fetch_add(1);
  maybeSend();
}

void WsSession::onTimer(beast::error_code ec) {
  timer_armed_ = false;
  if (ec) return;
  maybeSend();
}

void WsSession::onSendDeadline(std::uint64_t write, beast::error_code ec) {
  // Cancelled, or a deadline of a write that has completed since: nothing to do.
  if (ec || !writing_ || write != writes_ || finished_) return;
  core_.num_dropped_ws.fetch_add(1);
  finish();
}

void WsSession::finish() {
  if (finished_) return;
  finished_ = true;
  if (open_) {
    open_ = false;
    core_.ws_sessions.erase(this);
    core_.num_clients.fetch_sub(1);
  }
  timer_.cancel();
  send_deadline_.cancel();
  // Ends a read or write still in flight (which then completes with an error).
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
  beast::get_lowest_layer(ws_).close();
}

// --- ServerCore -------------------------------------------------------------------------------

void ServerCore::startAccept() {
  acceptor.async_accept(
      ioc, [this](beast::error_code ec, tcp::socket socket) { onAccept(ec, std::move(socket)); });
}

void ServerCore::onAccept(beast::error_code ec, tcp::socket socket) {
  if (stopping || ec == asio::error::operation_aborted) return;
  if (ec) {
    // E.g. out of file descriptors: try again shortly instead of spinning.
    accept_retry.expires_after(kAcceptRetryDelay);
    accept_retry.async_wait([this](beast::error_code timer_ec) {
      if (!timer_ec && !stopping) startAccept();
    });
    return;
  }
  if (connections.size() >= limits.max_connections) {
    // Over the cap: closed at once, so that the descriptor is back before the next accept.
    num_refused_connections.fetch_add(1);
    beast::error_code ignored;
    socket.close(ignored);
  } else {
    std::make_shared<HttpSession>(*this, std::move(socket))->start();
  }
  startAccept();
}

void ServerCore::notifyClients() {
  notify_pending.store(false);
  std::vector<std::shared_ptr<WsSession>> sessions;
  sessions.reserve(ws_sessions.size());
  for (WsSession* s : ws_sessions) {
    if (auto p = s->weak_from_this().lock()) sessions.push_back(std::move(p));
  }
  for (const auto& s : sessions) s->maybeSend();
}

void ServerCore::shutdownAll() {
  stopping = true;
  beast::error_code ignored;
  acceptor.close(ignored);
  accept_retry.cancel();
  // Closing never completes a handler inline, so no session goes away during the loop.
  const std::vector<Connection*> all(connections.begin(), connections.end());
  for (Connection* c : all) c->shutdown();
}

std::string urlHost(const std::string& address) {
  if (address.empty() || address == "0.0.0.0") return "127.0.0.1";
  if (address == "::") return "[::1]";
  if (address.find(':') != std::string::npos) return "[" + address + "]";
  return address;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

struct WebViewServer::Impl {
  Impl(WebViewContent content, Clock::duration interval, const WebViewLimits& limits)
      : core(std::move(content), interval, limits) {}
  ~Impl() { stop(); }

  void bind(const std::string& address, std::uint16_t requested_port) {
    const std::string where = address + ":" + std::to_string(requested_port);
    auto fail = [&where](const beast::error_code& ec) {
      throw std::runtime_error("cannot serve the web view on " + where + ": " + ec.message());
    };
    beast::error_code ec;
    tcp::resolver resolver(core.ioc);
    const auto results =
        resolver.resolve(address, std::to_string(requested_port),
                         tcp::resolver::passive | tcp::resolver::numeric_service, ec);
    if (ec) fail(ec);
    if (results.empty()) fail(asio::error::host_not_found);
    const tcp::endpoint endpoint = results.begin()->endpoint();
    core.acceptor.open(endpoint.protocol(), ec);
    if (ec) fail(ec);
    core.acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
    if (ec) fail(ec);
    core.acceptor.bind(endpoint, ec);
    if (ec) fail(ec);
    core.acceptor.listen(asio::socket_base::max_listen_connections, ec);
    if (ec) fail(ec);
    port = core.acceptor.local_endpoint(ec).port();
    if (ec) fail(ec);
    url = "http://" + urlHost(address) + ":" + std::to_string(port) + "/";
    const tcp::endpoint local = core.acceptor.local_endpoint(ec);
    if (ec) fail(ec);
    const std::string host = local.address().to_string();
    listen_address =
        (local.address().is_v6() ? "[" + host + "]" : host) + ":" + std::to_string(port);
  }

  void start() {
    core.startAccept();
    thread = std::thread([this] {
      for (;;) {
        try {
          core.ioc.run();  // returns once stop() has ended every connection
          return;
        } catch (const std::exception&) {
          // A handler threw (e.g. std::bad_alloc): that connection is lost, keep serving.
        }
      }
    });
  }

  void stop() {
    std::lock_guard<std::mutex> lock(stop_mutex);
    if (stopped) return;
    stopped = true;
    core.accepting_states.store(false);
    asio::post(core.ioc, [c = &core] { c->shutdownAll(); });
    if (thread.joinable()) thread.join();
  }

  ServerCore core;
  std::uint16_t port = 0;
  std::string url, listen_address;
  std::mutex stop_mutex;
  bool stopped = false;  // guarded by stop_mutex
  std::thread thread;
};

std::size_t defaultMaxConnections() {
  return std::clamp<std::size_t>(budgetedConnections(), 1, kMaxDefaultConnections);
}

WebViewLimits resolveWebViewLimits(WebViewLimits limits) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("web view: " + what); };
  auto checkTimeout = [&](const char* name, double s) {
    if (!std::isfinite(s) || s <= 0.0 || s > kMaxWebTimeout_s) {
      fail(std::string(name) + " " + std::to_string(s) + " s must be in (0, " +
           std::to_string(static_cast<int>(kMaxWebTimeout_s)) + "] s");
    }
  };
  checkTimeout("idle timeout", limits.idle_timeout_s);
  checkTimeout("WebSocket send timeout", limits.ws_send_timeout_s);
  if (limits.max_header_bytes < kMinHeaderBytes || limits.max_header_bytes > kMaxHeaderBytes) {
    fail("request header bound " + std::to_string(limits.max_header_bytes) + " bytes must be in [" +
         std::to_string(kMinHeaderBytes) + ", " + std::to_string(kMaxHeaderBytes) + "]");
  }
  if (limits.max_connections == 0) {
    limits.max_connections = defaultMaxConnections();
  } else {
    const std::size_t budget = std::min(budgetedConnections(), kMaxWebConnections);
    if (limits.max_connections > budget) {
      fail("max connections " + std::to_string(limits.max_connections) + " is more than " +
           std::to_string(budget) + " (at most " + std::to_string(kMaxWebConnections) + ", and " +
           std::to_string(kFdsPerWebConnection) +
           " descriptors each within half the soft descriptor limit " +
           std::to_string(descriptorBudget()) + "): lower it or raise `ulimit -n`");
    }
  }
  return limits;
}

WebViewServer::WebViewServer(const std::string& address, std::uint16_t port, WebViewContent content,
                             double max_rate_hz, const WebViewLimits& limits) {
  if (!std::isfinite(max_rate_hz) || max_rate_hz <= 0.0) {
    throw std::invalid_argument("web view: max_rate_hz must be finite and > 0, got " +
                                std::to_string(max_rate_hz));
  }
  std::error_code fs_ec;
  if (!std::filesystem::is_regular_file(std::filesystem::path(content.static_dir) / "index.html",
                                        fs_ec)) {
    throw std::runtime_error("web view: static directory '" + content.static_dir +
                             "' has no index.html");
  }
  const double interval_s = std::min(1.0 / max_rate_hz, kMaxSendIntervalS);
  impl_ = std::make_unique<Impl>(std::move(content), toDuration(interval_s),
                                 resolveWebViewLimits(limits));
  impl_->bind(address, port);
  impl_->start();
}

WebViewServer::~WebViewServer() = default;

std::uint16_t WebViewServer::getPort() const {
  return impl_->port;
}

std::string WebViewServer::getUrl() const {
  return impl_->url;
}

std::string WebViewServer::getListenAddress() const {
  return impl_->listen_address;
}

void WebViewServer::publish(std::string state_json) {
  ServerCore& core = impl_->core;
  if (!core.accepting_states.load()) return;
  auto state = std::make_shared<const std::string>(std::move(state_json));
  {
    std::lock_guard<std::mutex> lock(core.state_mutex);
    core.latest.swap(state);
    ++core.version;
  }
  // One wake-up of the server thread per burst of publishes.
  if (!core.notify_pending.exchange(true)) {
    asio::post(core.ioc, [c = &core] { c->notifyClients(); });
  }
}  // the previous state is released here, outside the lock

std::size_t WebViewServer::getNumClients() const {
  return impl_->core.num_clients.load();
}

std::uint64_t WebViewServer::getNumSent() const {
  return impl_->core.num_sent.load();
}

WebViewCounters WebViewServer::getCounters() const {
  const ServerCore& core = impl_->core;
  WebViewCounters c;
  c.open_connections = core.num_open.load();
  c.refused_connections = core.num_refused_connections.load();
  c.timed_out_requests = core.num_timed_out.load();
  c.dropped_ws_clients = core.num_dropped_ws.load();
  c.oversized_requests = core.num_oversized.load();
  c.refused_paths = core.num_refused_paths.load();
  return c;
}

const WebViewLimits& WebViewServer::getLimits() const {
  return impl_->core.limits;
}

void WebViewServer::stop() {
  impl_->stop();
}

}  // namespace haptictwin
