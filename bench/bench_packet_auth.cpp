// What authentication costs per datagram (docs/protocol.md, "Cost of the tag"): encode (+ seal)
// and verify (+) decode of a SensorPacket and a SetpointPacket, without and with a key (the
// benchmark's argument: 0 no key, 1 HMAC-SHA256 with a 32-byte key).
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <string>

#include "haptictwin/node/packet_auth.hpp"
#include "haptictwin/node/protocol.hpp"

namespace {

using namespace haptictwin;

PacketAuthenticator& key() {
  static PacketAuthenticator auth(PresharedKey::fromHex(std::string(64, '3'), "bench"));
  return auth;
}

SensorPacket sensor() {
  SensorPacket p;
  p.session = 0x0123456789ABCDEFULL;
  p.sequence = 1;
  p.wrench_F_H << 1.5, 0, -9.81, 0.01, -0.2, 3.0;
  p.X_HF.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).matrix();
  p.X_HF.translation() << 0.5, 0, 0.25;
  p.status = SensorPacket::kDeviceReady;
  return p;
}

SetpointPacket setpoint() {
  SetpointPacket p;
  p.session = 0x0123456789ABCDEFULL;
  p.sequence = 1;
  p.X_HF_setpoint = sensor().X_HF;
  p.num_joints = 7;
  for (int i = 0; i < 7; ++i) p.q[static_cast<std::size_t>(i)] = 0.1 * i;
  return p;
}

template <class Packet>
void encodeAndSeal(benchmark::State& state, Packet packet) {
  const bool keyed = state.range(0) != 0;
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  for (auto _ : state) {
    ++packet.sequence;
    std::size_t n = encode(packet, buf.data(), buf.size());
    if (keyed) n = key().seal(buf.data(), n, buf.size());
    benchmark::DoNotOptimize(n);
    benchmark::ClobberMemory();
  }
}

template <class Packet>
void verifyAndDecode(benchmark::State& state, const Packet& packet) {
  const bool keyed = state.range(0) != 0;
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  std::size_t n = encode(packet, buf.data(), buf.size());
  if (keyed) n = key().seal(buf.data(), n, buf.size());
  Packet out;
  for (auto _ : state) {
    const bool ok =
        (!keyed || key().verify(buf.data(), n)) && decode(buf.data(), n, out) == DecodeStatus::kOk;
    if (!ok) state.SkipWithError("rejected");
    benchmark::DoNotOptimize(out);
  }
}

void BM_SensorEncode(benchmark::State& state) {
  encodeAndSeal(state, sensor());
}
void BM_SensorDecode(benchmark::State& state) {
  verifyAndDecode(state, sensor());
}
void BM_SetpointEncode(benchmark::State& state) {
  encodeAndSeal(state, setpoint());
}
void BM_SetpointDecode(benchmark::State& state) {
  verifyAndDecode(state, setpoint());
}
BENCHMARK(BM_SensorEncode)->ArgName("key")->Arg(0)->Arg(1);
BENCHMARK(BM_SensorDecode)->ArgName("key")->Arg(0)->Arg(1);
BENCHMARK(BM_SetpointEncode)->ArgName("key")->Arg(0)->Arg(1);
BENCHMARK(BM_SetpointDecode)->ArgName("key")->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
