// An embedded HTTP + WebSocket server for the browser view of the live twin: it serves the
// built front-end and the robot model over HTTP and streams the newest twin state to every
// WebSocket client on /ws, rate-limited per client, the latest state winning.
//
// Routes (GET and HEAD only, anything else is 405; keep-alive supported):
//   /               static_dir/index.html (Cache-Control: no-cache)
//   /api/model      WebViewContent::model_json (application/json)
//   /api/model.glb  WebViewContent::model_glb (model/gltf-binary)
//   /ws             WebSocket upgrade: text messages, server to client only
//   /<path>         the file under static_dir (URL-decoded, query string ignored; a ".." segment
//                   is a 400), Content-Type by extension; a directory serves its index.html.
//                   Symbolic links are followed only while they stay inside static_dir: a file
//                   whose real path (every link resolved) is outside it is a 404, counted
//   anything else   404
//
// Limits (WebViewLimits, docs/visual.md): a cap on open connections, a deadline for each HTTP
// request, a deadline for each WebSocket message, a request header bound (431).
//
// The server runs on its own thread; Boost (Beast/Asio) is an implementation detail of the .cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace haptictwin {

/// What the web view serves besides the live state.
struct WebViewContent {
  std::string static_dir;               ///< the built front-end (index.html, assets/...)
  std::string model_json;               ///< served as /api/model
  std::vector<std::uint8_t> model_glb;  ///< served as /api/model.glb
};

/// The server's bounds, so that clients (idle, slow or hostile) can never take the app's file
/// descriptors, memory or thread.
struct WebViewLimits {
  /// Most connections open at once, HTTP and WebSocket together; one more is accepted and
  /// closed at once (counted in refused_connections). 0: defaultMaxConnections().
  std::size_t max_connections = 0;
  /// An HTTP connection must deliver one complete request within this (s) of its accept or of
  /// its previous response, or it is closed: bounds idle keep-alive clients and slow senders
  /// ("slowloris": a header trickled byte by byte gets no more time than silence). Also the
  /// time a client has to read a response.
  double idle_timeout_s = 30.0;
  /// A WebSocket message not completely written within this (s) drops its client: one that
  /// does not read holds a connection only this long.
  double ws_send_timeout_s = 10.0;
  /// Request line and header fields (bytes); more: 431 Request Header Fields Too Large.
  std::uint32_t max_header_bytes = 16 * 1024;
};

/// Longest WebViewLimits timeout (s): a day; longer would disable the bound, not tune it.
inline constexpr double kMaxWebTimeout_s = 86400.0;
/// Descriptors one connection may hold: its socket and the file being sent.
inline constexpr std::size_t kFdsPerWebConnection = 2;
/// Most connections a WebViewLimits may allow, whatever the descriptor limit (a browser view
/// has a handful of clients).
inline constexpr std::size_t kMaxWebConnections = 4096;
/// The default cap for the budget given by RLIMIT_NOFILE's soft limit: the web view may use at
/// most half the process's descriptors, kFdsPerWebConnection each, so the other half stays for
/// the app's own files (outputs, meshes, the device socket):
/// clamp(soft / (2 * kFdsPerWebConnection), 1, 256). With the common 1024: 256.
std::size_t defaultMaxConnections();

/// `limits` checked as the constructor does (std::invalid_argument naming the field, the value
/// and the bound), with max_connections resolved when 0.
WebViewLimits resolveWebViewLimits(WebViewLimits limits);

/// Connection counters (totals since start, except open_connections).
struct WebViewCounters {
  std::size_t open_connections = 0;       ///< HTTP and WebSocket connections open now
  std::uint64_t refused_connections = 0;  ///< over max_connections: closed at accept
  std::uint64_t timed_out_requests = 0;   ///< HTTP: no complete request (or read) in time
  std::uint64_t dropped_ws_clients = 0;   ///< WebSocket: a message not written in time
  std::uint64_t oversized_requests = 0;   ///< answered 431 (header) or 413 (body)
  std::uint64_t refused_paths = 0;        ///< resolved outside static_dir: 404
};

class WebViewServer {
 public:
  /// Binds address:port (dotted IPv4/IPv6 or a host name; port 0: an ephemeral port, see
  /// getPort()) and starts serving on a background thread. Throws std::runtime_error naming
  /// static_dir when it has no index.html, std::runtime_error
  /// "cannot serve the web view on <address>:<port>: <reason>" when the address cannot be
  /// resolved or bound (e.g. in use), and std::invalid_argument unless max_rate_hz is finite
  /// and > 0 and `limits` are valid: timeouts finite in (0, 86400] s, max_header_bytes in
  /// [1 KiB, 1 MiB], max_connections <= kMaxWebConnections and, when given, within half the
  /// descriptor budget (soft RLIMIT_NOFILE / (2 * kFdsPerWebConnection)); each message names the
  /// field, the value and the bound.
  WebViewServer(const std::string& address, std::uint16_t port, WebViewContent content,
                double max_rate_hz = 60.0, const WebViewLimits& limits = {});
  /// Stops (see stop()).
  ~WebViewServer();
  WebViewServer(const WebViewServer&) = delete;
  WebViewServer& operator=(const WebViewServer&) = delete;

  /// The bound port (the ephemeral one when 0 was asked for).
  std::uint16_t getPort() const;
  /// "http://<host>:<port>/" where host is the given address, 127.0.0.1 for 0.0.0.0 and [::1]
  /// for :: (IPv6 literals are bracketed).
  std::string getUrl() const;
  /// The address and port the server actually listens on, as bound ("127.0.0.1:8080",
  /// "0.0.0.0:8080", "[::]:8080"): unlike getUrl(), it says when every interface is served.
  std::string getListenAddress() const;

  /// Makes state_json the latest state. Thread-safe and cheap for the caller: one
  /// mutex-protected pointer swap and at most one wake-up of the server thread; no network I/O
  /// on the caller's thread (meant for a 30-60 Hz viewer thread, not a real-time one). Every
  /// WebSocket client is sent the newest state at most max_rate_hz times per second; a slow
  /// client skips states instead of queueing them (one message in flight per client), and a
  /// client that connects gets the latest state immediately.
  void publish(std::string state_json);

  /// Connected WebSocket clients (after their handshake, until their connection ends).
  std::size_t getNumClients() const;
  /// WebSocket messages sent (completely written) in total.
  std::uint64_t getNumSent() const;
  /// Thread-safe snapshot of the counters.
  WebViewCounters getCounters() const;
  /// The limits in force (max_connections resolved when 0 was given).
  const WebViewLimits& getLimits() const;

  /// Stops accepting, closes every connection (WebSocket clients see the TCP connection end)
  /// and joins the server thread. Idempotent; publish() after stop() is a no-op.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptictwin
