#pragma once
/// \file The capability map both sides send in authenticate (service 0, object 0, action 8), and
/// the authentication state the server adds to it (docs/naoqi_protocol.md, "Authentication"):
/// plain data and pure functions, no sockets.

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "anv1/nao/codec.hpp"
#include "anv1/nao/value.hpp"

namespace anv1::nao {

/// The signature of a capability map: string -> dynamic.
inline constexpr const char* kCapabilityMapSignature = "{sm}";
/// The key of the server's authentication state (an AuthState, sent as `I` or `i`).
inline constexpr const char* kAuthStateKey = "__qi_auth_state";
/// The key of the server's reason for refusing (a string), next to AuthState::Error.
inline constexpr const char* kAuthErrorReasonKey = "__qi_auth_err_reason";
/// The keys of a client's credentials (NAOqi 2.9 / Pepper); strings.
inline constexpr const char* kAuthUserKey = "auth_user";
inline constexpr const char* kAuthTokenKey = "auth_token";  ///< see kAuthUserKey

/// Values of kAuthStateKey.
enum class AuthState : std::uint32_t {
  Error = 1,     ///< refused; kAuthErrorReasonKey may say why
  Continue = 2,  ///< the server wants another round (the client sends its credentials again)
  Done = 3       ///< authenticated
};

/// A capability map, in the order sent. Each value travels inside a dynamic, as its own type.
struct CapabilityMap {
  std::vector<std::pair<std::string, Value>> entries;  ///< name -> value (dynamics unwrapped)

  /// The value of `name`, or nullptr.
  const Value* find(std::string_view name) const;
};

/// `caps` as a value of type kCapabilityMapSignature.
Value capability_map_value(const CapabilityMap& caps);
/// Reads a decoded capability map (a map, also inside a dynamic); entries whose key is not a
/// string are skipped, as a peer's extension we cannot name. ProtocolError when it is no map.
CapabilityMap capability_map_from_value(const Value& v);
/// The bytes of an authenticate call's or reply's body.
std::string encode_capability_map(const CapabilityMap& caps);
/// Decodes an authenticate body (bounded by `limits`, as decode); ProtocolError when truncated or
/// malformed.
CapabilityMap decode_capability_map(std::string_view body, const DecodeLimits& limits = {});

}  // namespace anv1::nao
