// A thin POSIX IPv4 UDP socket for the node <-> device protocol (node/protocol.hpp).
//
// Set-up calls (bind, resolve, setPeer(host, port)) may allocate and throw
// std::runtime_error; the per-cycle calls (send, sendTo, receive, waitReadable) never allocate
// or throw, and never block except waitReadable() up to its timeout.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace haptictwin {

/// An IPv4 address and UDP port.
struct UdpEndpoint {
  std::uint32_t address = 0;  ///< IPv4 address in host byte order (0x7F000001 is 127.0.0.1)
  std::uint16_t port = 0;

  /// "a.b.c.d:port".
  std::string toString() const;

  friend bool operator==(const UdpEndpoint& a, const UdpEndpoint& b) noexcept {
    return a.address == b.address && a.port == b.port;
  }
  friend bool operator!=(const UdpEndpoint& a, const UdpEndpoint& b) noexcept { return !(a == b); }
};

/// The least receive-buffer space the kernel charges per queued datagram (bytes): the socket
/// buffer (sk_buff) and its shared info, whatever the payload. Measured on loopback (Linux 6.18):
/// 832 bytes for datagrams of 1 to 152 bytes (256 fit the default 212992-byte buffer); 512 is a
/// lower bound for any driver, so rcvbuf / 512 datagrams is at least the queue's capacity.
inline constexpr std::size_t kMinDatagramCharge_bytes = 512;

/// The receive buffer bind() asks for (bytes, SO_RCVBUF), whatever the host's default: hosts
/// tuned for DDS set net.core.rmem_default to tens of MB, and draining such a queue once would
/// cost tens of ms. Linux grants twice this (its bookkeeping), at most 2 * net.core.rmem_max:
/// 256 KiB, about 315 queued datagrams of the protocol's sizes (832 bytes each on loopback), 0.3
/// s of a 1 kHz stream.
inline constexpr std::size_t kReceiveBufferRequest_bytes = 128 * 1024;

/// The most datagrams one drain takes, whatever the kernel granted: the capacity of a full
/// granted buffer (2 * kReceiveBufferRequest_bytes / kMinDatagramCharge_bytes).
inline constexpr std::size_t kMaxDrainPerPoll =
    2 * kReceiveBufferRequest_bytes / kMinDatagramCharge_bytes;

/// The drain bound for a granted receive buffer of rcvbuf_bytes: its queue's capacity
/// (rcvbuf_bytes / kMinDatagramCharge_bytes), at least one batch, at most kMaxDrainPerPoll.
std::size_t drainBoundFor(std::size_t rcvbuf_bytes) noexcept;

/// Datagrams taken per receiveMany() call (one recvmmsg).
inline constexpr int kMaxDatagramBatch = 64;

/// Caller-owned storage for receiveMany(): kMaxDatagramBatch datagrams of up to kBytes each.
template <std::size_t kBytes>
struct DatagramBatch {
  static constexpr std::size_t kStride = kBytes;
  std::array<std::uint8_t, kBytes * kMaxDatagramBatch> bytes{};
  std::array<long, kMaxDatagramBatch> size{};  ///< each datagram's true size (bytes)
  std::array<UdpEndpoint, kMaxDatagramBatch> from{};
  std::uint8_t* data(int i) noexcept { return bytes.data() + static_cast<std::size_t>(i) * kBytes; }
};

class UdpSocket {
 public:
  /// A closed socket (isOpen() false): every send fails, receive returns -1.
  UdpSocket() noexcept = default;
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// Opens a socket bound to host (dotted IPv4, a host name, or "0.0.0.0" for every interface)
  /// and port (0: an ephemeral port, see getLocalPort()). Throws std::runtime_error
  /// "cannot bind UDP <host>:<port>: <reason>".
  static UdpSocket bind(const std::string& host, std::uint16_t port);

  /// Resolves host (dotted IPv4 or a host name) to an IPv4 endpoint. Throws std::runtime_error
  /// "invalid UDP address <host>:<port>: <reason>" (port 0 is invalid too).
  static UdpEndpoint resolve(const std::string& host, std::uint16_t port);

  bool isOpen() const noexcept { return fd_ >= 0; }
  /// The port the socket is bound to (0 if closed).
  std::uint16_t getLocalPort() const noexcept { return local_.port; }
  /// The address and port the socket is bound to (0.0.0.0:0 if closed).
  const UdpEndpoint& getLocalEndpoint() const noexcept { return local_; }

  /// Sets the destination of send(). The string form throws as resolve() does.
  void setPeer(const std::string& host, std::uint16_t port);
  void setPeer(const UdpEndpoint& peer) noexcept;
  /// connect()s the socket to peer and makes it the peer: from then on the kernel delivers only
  /// datagrams from exactly that address and port, and drops the others before they take space
  /// in the receive queue (counted machine-wide as Udp NoPorts in /proc/net/snmp). Throws
  /// std::runtime_error "cannot connect UDP <local> to <peer>: <reason>".
  void connect(const UdpEndpoint& peer);
  bool hasPeer() const noexcept { return has_peer_; }
  /// The current peer (meaningless unless hasPeer()).
  const UdpEndpoint& getPeer() const noexcept { return peer_; }

  /// Learn-peer mode: every received datagram makes its sender the peer, so that send()
  /// answers whoever spoke last (the device side uses this to answer the node). A bridge that
  /// wants to answer only valid packets leaves this off and calls setPeer(from) after decoding.
  void setLearnPeer(bool learn) noexcept { learn_peer_ = learn; }
  bool getLearnPeer() const noexcept { return learn_peer_; }

  /// Sends one datagram of len bytes to the peer without blocking. False (and counted by
  /// getNumSendErrors()) if there is no peer, the socket is closed, or the send failed
  /// (including a full socket buffer).
  bool send(const std::uint8_t* data, std::size_t len) noexcept;
  /// As send(), to the given endpoint.
  bool sendTo(const UdpEndpoint& to, const std::uint8_t* data, std::size_t len) noexcept;

  /// Takes one pending datagram without blocking: copies at most cap bytes into buf and
  /// returns the datagram's true size, which exceeds cap when it was truncated (so a buffer of
  /// kMaxPacketSize bytes makes the decoder reject an oversize datagram as wrong size; only
  /// min(result, cap) bytes of buf are valid). Returns -1 when nothing is pending (or on an
  /// error, counted by getNumReceiveErrors()). If from is not null it receives the sender.
  long receive(std::uint8_t* buf, std::size_t cap, UdpEndpoint* from = nullptr) noexcept;

  /// Takes up to `count` (at most kMaxDatagramBatch) pending datagrams in one system call
  /// (recvmmsg), without blocking: datagram i goes to bufs + i * stride (at most stride bytes),
  /// its true size to sizes[i] (larger than stride when truncated) and its sender to from[i].
  /// Returns how many were taken (0: none pending, or an error, counted as receive()'s).
  int receiveMany(std::uint8_t* bufs, std::size_t stride, long* sizes, UdpEndpoint* from,
                  int count) noexcept;
  template <std::size_t kBytes>
  int receiveMany(DatagramBatch<kBytes>& batch, int count = kMaxDatagramBatch) noexcept {
    return receiveMany(batch.bytes.data(), kBytes, batch.size.data(), batch.from.data(), count);
  }

  /// The receive buffer the kernel granted the socket (bytes, SO_RCVBUF as read back after
  /// bind() asked for kReceiveBufferRequest_bytes), and the drain bound for it
  /// (drainBoundFor): draining that many per cycle empties a full queue whenever the kernel
  /// granted at most twice the request (Linux doubles it exactly); a larger grant (the request
  /// refused, a host default kept) is drained kMaxDrainPerPoll at a time, the rest next cycle.
  std::size_t getReceiveBufferSize() const noexcept { return rcvbuf_bytes_; }
  std::size_t getDrainBound() const noexcept { return drainBoundFor(rcvbuf_bytes_); }
  /// Datagrams the kernel dropped for this socket because its queue was full (SO_RXQ_OVFL, as
  /// of the last datagram receiveMany() took; 0 where the kernel does not report it).
  std::uint64_t getNumKernelDrops() const noexcept { return num_kernel_drops_; }

  /// Waits until a datagram is pending or timeout_s (s) has passed; a timeout <= 0 (or NaN)
  /// only checks. True if a datagram is pending.
  bool waitReadable(double timeout_s) noexcept;

  /// Closes the socket (also done by the destructor); idempotent.
  void close() noexcept;

  std::uint64_t getNumSendErrors() const noexcept { return num_send_errors_; }
  std::uint64_t getNumReceiveErrors() const noexcept { return num_receive_errors_; }
  /// Received datagrams larger than the buffer given to receive().
  std::uint64_t getNumTruncated() const noexcept { return num_truncated_; }

 private:
  int fd_ = -1;
  UdpEndpoint local_;
  bool has_peer_ = false;
  bool learn_peer_ = false;
  UdpEndpoint peer_;
  std::uint64_t num_send_errors_ = 0;
  std::uint64_t num_receive_errors_ = 0;
  std::uint64_t num_truncated_ = 0;
  std::size_t rcvbuf_bytes_ = 0;
  std::uint64_t num_kernel_drops_ = 0;
};

/// Takes every pending datagram from socket, in batches, but at most max_datagrams (a flood
/// cannot stretch the cycle beyond that), calling handle(data, size, from) for each in arrival
/// order; size may exceed Batch::kStride (truncated: only kStride bytes are valid). Returns how
/// many were taken; when that is max_datagrams, some may still be pending.
template <class Batch, class Handler>
std::size_t drainSocket(UdpSocket& socket, Batch& batch, std::size_t max_datagrams,
                        Handler&& handle) noexcept {
  std::size_t taken = 0;
  while (taken < max_datagrams) {
    const std::size_t want = max_datagrams - taken;
    const int n = socket.receiveMany(batch, want < static_cast<std::size_t>(kMaxDatagramBatch)
                                                ? static_cast<int>(want)
                                                : kMaxDatagramBatch);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      handle(batch.data(i), static_cast<std::size_t>(batch.size[k]), batch.from[k]);
    }
    taken += static_cast<std::size_t>(n);
    if (n < kMaxDatagramBatch) break;  // the queue is empty (or an error)
  }
  return taken;
}

}  // namespace haptictwin
