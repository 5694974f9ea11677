#pragma once
/// \file The TLS transport's fuzz entry point, shared by the libFuzzer target (fuzz/, clang only) and a
/// GoogleTest that feeds it random and mutated inputs with any compiler.

#include <cstddef>
#include <cstdint>

namespace anv1::nao {

/// Runs the client's TLS path (TcpStream over a socketpair, as a tcps:// connection does) against a
/// peer the input plays. data[0] picks how: even, the rest of the input is all the server ever sends,
/// from its first byte (handshake records, alerts, garbage), then it closes; odd, a real TLS server
/// (this library's, on a thread) completes the handshake and sends the input from data[2] on as
/// application data in records of 1 + data[1] bytes, then closes, and the client reads qi messages
/// until the stream ends. Only NetworkError (CertificateError included) and ProtocolError may come out,
/// and every wait must end well before its 2 s deadline (the peer has closed, so a TimeoutError is a
/// hang): anything else (another exception, a crash, a sanitizer report) is a bug. Returns 0.
int fuzz_tls_client(const std::uint8_t* data, std::size_t size);

}  // namespace anv1::nao
