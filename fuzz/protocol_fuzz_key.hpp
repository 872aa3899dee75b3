// The key of fuzz_protocol's keyed sessions, which protocol_seeds also seals its tagged seeds
// with (so that the fuzzer starts from datagrams that pass the tag check).
#pragma once

namespace haptictwin::fuzz {

inline constexpr const char* kProtocolFuzzKeyHex =
    "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa";

}  // namespace haptictwin::fuzz
