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
//                   is a 400), Content-Type by extension; a directory serves its index.html
//   anything else   404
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

class WebViewServer {
 public:
  /// Binds address:port (dotted IPv4/IPv6 or a host name; port 0: an ephemeral port, see
  /// getPort()) and starts serving on a background thread. Throws std::runtime_error naming
  /// static_dir when it has no index.html, std::runtime_error
  /// "cannot serve the web view on <address>:<port>: <reason>" when the address cannot be
  /// resolved or bound (e.g. in use), and std::invalid_argument unless max_rate_hz is finite
  /// and > 0.
  WebViewServer(const std::string& address, std::uint16_t port, WebViewContent content,
                double max_rate_hz = 60.0);
  /// Stops (see stop()).
  ~WebViewServer();
  WebViewServer(const WebViewServer&) = delete;
  WebViewServer& operator=(const WebViewServer&) = delete;

  /// The bound port (the ephemeral one when 0 was asked for).
  std::uint16_t getPort() const;
  /// "http://<host>:<port>/" where host is the given address, 127.0.0.1 for 0.0.0.0 and [::1]
  /// for :: (IPv6 literals are bracketed).
  std::string getUrl() const;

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

  /// Stops accepting, closes every connection (WebSocket clients see the TCP connection end)
  /// and joins the server thread. Idempotent; publish() after stop() is a no-op.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptictwin
