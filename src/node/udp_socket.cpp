#include "haptictwin/node/udp_socket.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <utility>

namespace haptictwin {

namespace {

sockaddr_in toSockaddr(const UdpEndpoint& endpoint) noexcept {
  sockaddr_in addr;
  std::memset(&addr, 0, sizeof addr);
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(endpoint.address);
  addr.sin_port = htons(endpoint.port);
  return addr;
}

UdpEndpoint fromSockaddr(const sockaddr_in& addr) noexcept {
  UdpEndpoint endpoint;
  endpoint.address = ntohl(addr.sin_addr.s_addr);
  endpoint.port = ntohs(addr.sin_port);
  return endpoint;
}

// Resolves host to an IPv4 address (host byte order); on failure returns false and sets reason.
bool resolveHost(const std::string& host, std::uint32_t& address, std::string& reason) {
  in_addr numeric;
  if (inet_pton(AF_INET, host.c_str(), &numeric) == 1) {
    address = ntohl(numeric.s_addr);
    return true;
  }
  if (host.empty()) {
    reason = "empty host";
    return false;
  }
  addrinfo hints;
  std::memset(&hints, 0, sizeof hints);
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* result = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &result);
  if (rc != 0 || result == nullptr) {
    reason = rc == EAI_SYSTEM ? std::strerror(errno) : gai_strerror(rc);
    if (result != nullptr) freeaddrinfo(result);
    return false;
  }
  sockaddr_in addr;
  std::memcpy(&addr, result->ai_addr, sizeof addr);
  freeaddrinfo(result);
  address = ntohl(addr.sin_addr.s_addr);
  return true;
}

std::string describe(const std::string& host, std::uint16_t port) {
  return host + ":" + std::to_string(port);
}

}  // namespace

std::size_t drainBoundFor(std::size_t rcvbuf_bytes) noexcept {
  const std::size_t capacity = rcvbuf_bytes / kMinDatagramCharge_bytes;
  const auto batch = static_cast<std::size_t>(kMaxDatagramBatch);
  return std::min(std::max(capacity, batch), kMaxDrainPerPoll);
}

std::string UdpEndpoint::toString() const {
  return std::to_string((address >> 24) & 0xFFu) + "." + std::to_string((address >> 16) & 0xFFu) +
         "." + std::to_string((address >> 8) & 0xFFu) + "." + std::to_string(address & 0xFFu) +
         ":" + std::to_string(port);
}

UdpSocket::~UdpSocket() {
  close();
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      local_(std::exchange(other.local_, UdpEndpoint{})),
      has_peer_(std::exchange(other.has_peer_, false)),
      learn_peer_(std::exchange(other.learn_peer_, false)),
      peer_(other.peer_),
      num_send_errors_(other.num_send_errors_),
      num_receive_errors_(other.num_receive_errors_),
      num_truncated_(other.num_truncated_),
      rcvbuf_bytes_(other.rcvbuf_bytes_),
      num_kernel_drops_(other.num_kernel_drops_) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    local_ = std::exchange(other.local_, UdpEndpoint{});
    has_peer_ = std::exchange(other.has_peer_, false);
    learn_peer_ = std::exchange(other.learn_peer_, false);
    peer_ = other.peer_;
    num_send_errors_ = other.num_send_errors_;
    num_receive_errors_ = other.num_receive_errors_;
    num_truncated_ = other.num_truncated_;
    rcvbuf_bytes_ = other.rcvbuf_bytes_;
    num_kernel_drops_ = other.num_kernel_drops_;
  }
  return *this;
}

UdpSocket UdpSocket::bind(const std::string& host, std::uint16_t port) {
  const std::string prefix = "cannot bind UDP " + describe(host, port) + ": ";
  std::uint32_t address = 0;
  std::string reason;
  if (!resolveHost(host, address, reason)) throw std::runtime_error(prefix + reason);
  UdpSocket socket;
  socket.fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (socket.fd_ < 0) throw std::runtime_error(prefix + std::strerror(errno));
  const sockaddr_in addr = toSockaddr(UdpEndpoint{address, port});
  if (::bind(socket.fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    throw std::runtime_error(prefix + std::strerror(errno));
  }
  sockaddr_in local;
  socklen_t local_len = sizeof local;
  if (getsockname(socket.fd_, reinterpret_cast<sockaddr*>(&local), &local_len) != 0) {
    throw std::runtime_error(prefix + std::strerror(errno));
  }
  socket.local_ = fromSockaddr(local);
  // A stated buffer, not the host's default (a failure leaves the default: the drain bound's
  // clamp still holds).
  const int request = static_cast<int>(kReceiveBufferRequest_bytes);
  setsockopt(socket.fd_, SOL_SOCKET, SO_RCVBUF, &request, sizeof request);
  int rcvbuf = 0;
  socklen_t rcvbuf_len = sizeof rcvbuf;
  if (getsockopt(socket.fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, &rcvbuf_len) == 0 && rcvbuf > 0) {
    socket.rcvbuf_bytes_ = static_cast<std::size_t>(rcvbuf);
  }
  // The kernel's count of datagrams it dropped for a full queue, delivered with each datagram.
  const int on = 1;
  setsockopt(socket.fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
  return socket;
}

UdpEndpoint UdpSocket::resolve(const std::string& host, std::uint16_t port) {
  const std::string prefix = "invalid UDP address " + describe(host, port) + ": ";
  if (port == 0) throw std::runtime_error(prefix + "port 0");
  std::uint32_t address = 0;
  std::string reason;
  if (!resolveHost(host, address, reason)) throw std::runtime_error(prefix + reason);
  return UdpEndpoint{address, port};
}

void UdpSocket::setPeer(const std::string& host, std::uint16_t port) {
  setPeer(resolve(host, port));
}

void UdpSocket::setPeer(const UdpEndpoint& peer) noexcept {
  peer_ = peer;
  has_peer_ = true;
}

void UdpSocket::connect(const UdpEndpoint& peer) {
  const sockaddr_in addr = toSockaddr(peer);
  if (fd_ < 0 || ::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    throw std::runtime_error("cannot connect UDP " + local_.toString() + " to " + peer.toString() +
                             ": " + (fd_ < 0 ? "socket closed" : std::strerror(errno)));
  }
  setPeer(peer);
}

bool UdpSocket::send(const std::uint8_t* data, std::size_t len) noexcept {
  if (!has_peer_) {
    ++num_send_errors_;
    return false;
  }
  return sendTo(peer_, data, len);
}

bool UdpSocket::sendTo(const UdpEndpoint& to, const std::uint8_t* data, std::size_t len) noexcept {
  if (fd_ < 0 || (data == nullptr && len > 0)) {
    ++num_send_errors_;
    return false;
  }
  const sockaddr_in addr = toSockaddr(to);
  ssize_t sent;
  do {
    sent = ::sendto(fd_, data, len, MSG_DONTWAIT | MSG_NOSIGNAL,
                    reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  } while (sent < 0 && errno == EINTR);
  if (sent < 0 || static_cast<std::size_t>(sent) != len) {
    ++num_send_errors_;
    return false;
  }
  return true;
}

long UdpSocket::receive(std::uint8_t* buf, std::size_t cap, UdpEndpoint* from) noexcept {
  if (fd_ < 0) return -1;
  sockaddr_in addr;
  socklen_t addr_len = sizeof addr;
  ssize_t size;
  do {
    // MSG_TRUNC: return the datagram's real length even when it did not fit into buf.
    size = ::recvfrom(fd_, buf, cap, MSG_DONTWAIT | MSG_TRUNC, reinterpret_cast<sockaddr*>(&addr),
                      &addr_len);
  } while (size < 0 && errno == EINTR);
  if (size < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK) ++num_receive_errors_;
    return -1;
  }
  if (static_cast<std::size_t>(size) > cap) ++num_truncated_;
  const UdpEndpoint sender = fromSockaddr(addr);
  if (from != nullptr) *from = sender;
  if (learn_peer_) setPeer(sender);
  return static_cast<long>(size);
}

int UdpSocket::receiveMany(std::uint8_t* bufs, std::size_t stride, long* sizes, UdpEndpoint* from,
                           int count) noexcept {
  if (fd_ < 0 || bufs == nullptr || sizes == nullptr || count <= 0) return 0;
  if (count > kMaxDatagramBatch) count = kMaxDatagramBatch;
  // Everything on the stack: no allocation per cycle.
  mmsghdr msgs[kMaxDatagramBatch];
  iovec iov[kMaxDatagramBatch];
  sockaddr_in addr[kMaxDatagramBatch];
  alignas(cmsghdr) std::uint8_t control[kMaxDatagramBatch][CMSG_SPACE(sizeof(std::uint32_t))];
  std::memset(msgs, 0, sizeof(mmsghdr) * static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    iov[i].iov_base = bufs + k * stride;
    iov[i].iov_len = stride;
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
    msgs[i].msg_hdr.msg_name = &addr[i];
    msgs[i].msg_hdr.msg_namelen = sizeof addr[i];
    msgs[i].msg_hdr.msg_control = control[i];
    msgs[i].msg_hdr.msg_controllen = sizeof control[i];
  }
  int n;
  do {
    // MSG_TRUNC: each msg_len is the datagram's real length even when it did not fit.
    n = ::recvmmsg(fd_, msgs, static_cast<unsigned>(count), MSG_DONTWAIT | MSG_TRUNC, nullptr);
  } while (n < 0 && errno == EINTR);
  if (n < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK) ++num_receive_errors_;
    return 0;
  }
  for (int i = 0; i < n; ++i) {
    sizes[i] = static_cast<long>(msgs[i].msg_len);
    if (msgs[i].msg_len > stride) ++num_truncated_;
    const UdpEndpoint sender = fromSockaddr(addr[i]);
    if (from != nullptr) from[i] = sender;
    if (learn_peer_) setPeer(sender);
    for (cmsghdr* c = CMSG_FIRSTHDR(&msgs[i].msg_hdr); c != nullptr;
         c = CMSG_NXTHDR(&msgs[i].msg_hdr, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        num_kernel_drops_ = drops;
      }
    }
  }
  return n;
}

bool UdpSocket::waitReadable(double timeout_s) noexcept {
  if (fd_ < 0) return false;
  if (!(timeout_s > 0.0)) timeout_s = 0.0;
  if (timeout_s > 1e6) timeout_s = 1e6;
  const double whole = std::floor(timeout_s);
  timespec timeout;
  timeout.tv_sec = static_cast<time_t>(whole);
  timeout.tv_nsec = static_cast<long>((timeout_s - whole) * 1e9);
  if (timeout.tv_nsec > 999999999L) timeout.tv_nsec = 999999999L;
  pollfd pfd;
  pfd.fd = fd_;
  pfd.events = POLLIN;
  pfd.revents = 0;
  // Waits the remaining time again after a signal interrupted the wait.
  timespec deadline;
  clock_gettime(CLOCK_MONOTONIC, &deadline);
  deadline.tv_sec += timeout.tv_sec;
  deadline.tv_nsec += timeout.tv_nsec;
  if (deadline.tv_nsec >= 1000000000L) {
    deadline.tv_nsec -= 1000000000L;
    ++deadline.tv_sec;
  }
  for (;;) {
    const int rc = ppoll(&pfd, 1, &timeout, nullptr);
    if (rc > 0) return (pfd.revents & POLLIN) != 0;
    if (rc == 0 || errno != EINTR) return false;
    timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    long long left_ns = (static_cast<long long>(deadline.tv_sec) - now.tv_sec) * 1000000000LL +
                        (deadline.tv_nsec - now.tv_nsec);
    if (left_ns < 0) left_ns = 0;
    timeout.tv_sec = static_cast<time_t>(left_ns / 1000000000LL);
    timeout.tv_nsec = static_cast<long>(left_ns % 1000000000LL);
  }
}

void UdpSocket::close() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  local_ = UdpEndpoint{};
}

}  // namespace haptictwin
