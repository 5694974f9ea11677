#pragma once
/// \file The NAOqi client's settings: timeouts, the message size bound, credentials, the CA file that
/// tcps:// servers are verified against, the cancel flag.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

#include "anv1/nao/message.hpp"

namespace anv1::nao {

/// Client settings, shared by every connection of a Session. Validated by Connection and Session.
struct SessionOptions {
  std::chrono::milliseconds connect_timeout{5000};  ///< per connect (TCP, and TLS's handshake), 1 ms .. 10 min
  std::chrono::milliseconds call_timeout{10000};    ///< per call, request to reply, 1 ms .. 10 min
  std::uint32_t max_message_bytes = kDefaultMaxBody;  ///< largest body accepted, 1 KiB .. 1 GiB
  std::string auth_user;   ///< sent as auth_user when not empty (NAOqi 2.9 / Pepper)
  std::string auth_token;  ///< sent as auth_token when not empty
  /// tcps:// only: when set, the server's certificate must verify against the PEM CA certificates in
  /// this file and name the host connected to, or the connect fails (CertificateError). Empty: the
  /// connection is encrypted but the server is not verified (libqi's default). Set with tcp://, a
  /// ConfigError: nothing would be verified.
  std::string ca_file;
  const std::atomic<bool>* cancel = nullptr;  ///< raise to abort waits (Ctrl-C); may be null
  /// Throws ConfigError naming `prefix`.<field> and its allowed range.
  void validate(const std::string& prefix = "SessionOptions") const;
};

}  // namespace anv1::nao
