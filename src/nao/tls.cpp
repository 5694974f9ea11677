// TLS over OpenSSL on a non-blocking socket: contexts, the handshake, records in and out. The socket
// is reached through a BIO of our own (send with MSG_NOSIGNAL), since OpenSSL's writes with write()
// and a peer gone would raise SIGPIPE.
#include "anv1/nao/tls.hpp"

#include <arpa/inet.h>
#include <openssl/err.h>
#include <openssl/ssl.h>
#include <openssl/x509v3.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <utility>

#include "anv1/core/validate.hpp"
#include "anv1/nao/errors.hpp"

namespace anv1::nao {

namespace {

int fd_of(BIO* b) { return static_cast<int>(reinterpret_cast<std::intptr_t>(BIO_get_data(b))); }

int bio_write(BIO* b, const char* data, int n) {
  BIO_clear_retry_flags(b);
  const ssize_t r = ::send(fd_of(b), data, static_cast<std::size_t>(n), MSG_NOSIGNAL);
  if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) BIO_set_retry_write(b);
  return static_cast<int>(r);
}

int bio_read(BIO* b, char* data, int n) {
  BIO_clear_retry_flags(b);
  const ssize_t r = ::recv(fd_of(b), data, static_cast<std::size_t>(n), 0);
  if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) BIO_set_retry_read(b);
  return static_cast<int>(r);
}

int bio_puts(BIO* b, const char* s) { return bio_write(b, s, static_cast<int>(std::strlen(s))); }

long bio_ctrl(BIO*, int cmd, long, void*) { return cmd == BIO_CTRL_FLUSH ? 1 : 0; }

int bio_create(BIO* b) {
  BIO_set_init(b, 1);
  return 1;
}

const BIO_METHOD* socket_method() {
  static BIO_METHOD* const m = [] {
    BIO_METHOD* mm = BIO_meth_new(BIO_get_new_index() | BIO_TYPE_SOURCE_SINK | BIO_TYPE_DESCRIPTOR, "anv1 socket");
    if (!mm || !BIO_meth_set_write(mm, bio_write) || !BIO_meth_set_read(mm, bio_read) ||
        !BIO_meth_set_puts(mm, bio_puts) || !BIO_meth_set_ctrl(mm, bio_ctrl) || !BIO_meth_set_create(mm, bio_create))
      throw NetworkError("TLS: cannot set up OpenSSL's socket BIO");
    return mm;
  }();
  return m;
}

// OpenSSL's reason for the last error of this thread ("wrong version number"), and clears the queue.
std::string openssl_reason() {
  const unsigned long e = ERR_peek_last_error();
  ERR_clear_error();
  if (e == 0) return "unknown OpenSSL error";
  const char* r = ERR_reason_error_string(e);
  char buf[256];
  if (!r) {
    ERR_error_string_n(e, buf, sizeof buf);
    r = buf;
  }
  return r;
}

// A file the user named, as ConfigError wants it: "'path' (why)" when it is not a readable file.
std::string unreadable(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return "not a regular file";
  if (::access(path.c_str(), R_OK) != 0) return std::strerror(errno);
  return "";
}

SSL_CTX* new_context(const SSL_METHOD* method) {
  SSL_CTX* ctx = SSL_CTX_new(method);
  if (!ctx) throw NetworkError("TLS: cannot create an OpenSSL context: " + openssl_reason());
  SSL_CTX_set_min_proto_version(ctx, TLS1_2_VERSION);
  // The callers retry a write with what is left from where it stopped, not always at the same address.
  SSL_CTX_set_mode(ctx, SSL_MODE_ENABLE_PARTIAL_WRITE | SSL_MODE_ACCEPT_MOVING_WRITE_BUFFER);
  return ctx;
}

bool is_ip_address(const std::string& host) {
  unsigned char buf[sizeof(in6_addr)];
  return ::inet_pton(AF_INET, host.c_str(), buf) == 1 || ::inet_pton(AF_INET6, host.c_str(), buf) == 1;
}

}  // namespace

TlsContext::TlsContext(ssl_ctx_st* ctx, bool server, std::string ca_file)
    : ctx_(ctx), server_(server), ca_file_(std::move(ca_file)) {}

TlsContext::~TlsContext() { SSL_CTX_free(ctx_); }

std::shared_ptr<const TlsContext> TlsContext::client(const std::string& ca_file) {
  SSL_CTX* ctx = new_context(TLS_client_method());
  std::shared_ptr<const TlsContext> c(new TlsContext(ctx, false, ca_file));
  if (!ca_file.empty()) {
    const std::string field = "SessionOptions.ca_file", requirement = "a readable PEM file of CA certificates";
    if (const std::string why = unreadable(ca_file); !why.empty()) fail_setting(field, requirement, "'" + ca_file + "' (" + why + ")");
    ERR_clear_error();
    if (SSL_CTX_load_verify_locations(ctx, ca_file.c_str(), nullptr) != 1)
      fail_setting(field, requirement, "'" + ca_file + "' (" + openssl_reason() + ")");
    SSL_CTX_set_verify(ctx, SSL_VERIFY_PEER, nullptr);
  }
  return c;
}

std::shared_ptr<const TlsContext> TlsContext::server(const std::string& cert_file, const std::string& key_file) {
  const std::string cert_field = "SimServerConfig.cert_file", key_field = "SimServerConfig.key_file";
  const std::string cert_req = "a readable PEM certificate file", key_req = "a readable PEM private key file";
  if (const std::string why = unreadable(cert_file); !why.empty()) fail_setting(cert_field, cert_req, "'" + cert_file + "' (" + why + ")");
  if (const std::string why = unreadable(key_file); !why.empty()) fail_setting(key_field, key_req, "'" + key_file + "' (" + why + ")");
  SSL_CTX* ctx = new_context(TLS_server_method());
  std::shared_ptr<const TlsContext> c(new TlsContext(ctx, true, ""));
  ERR_clear_error();
  if (SSL_CTX_use_certificate_chain_file(ctx, cert_file.c_str()) != 1)
    fail_setting(cert_field, cert_req, "'" + cert_file + "' (" + openssl_reason() + ")");
  const auto mismatch = [&] {
    ERR_clear_error();
    fail_setting(key_field, "the private key of the certificate in " + cert_file, "'" + key_file + "' (a different key)");
  };
  if (SSL_CTX_use_PrivateKey_file(ctx, key_file.c_str(), SSL_FILETYPE_PEM) != 1) {
    const unsigned long e = ERR_peek_last_error();
    if (ERR_GET_LIB(e) == ERR_LIB_X509 &&
        (ERR_GET_REASON(e) == X509_R_KEY_VALUES_MISMATCH || ERR_GET_REASON(e) == X509_R_KEY_TYPE_MISMATCH))
      mismatch();
    fail_setting(key_field, key_req, "'" + key_file + "' (" + openssl_reason() + ")");
  }
  // A key of another type is taken, and the certificate dropped instead: this says which it was.
  if (SSL_CTX_check_private_key(ctx) != 1) mismatch();
  return c;
}

TlsConnection::TlsConnection(std::shared_ptr<const TlsContext> context, int fd, const std::string& host, std::string peer)
    : context_(std::move(context)), peer_(std::move(peer)), host_(host) {
  ssl_ = SSL_new(context_->native());
  BIO* bio = ssl_ ? BIO_new(socket_method()) : nullptr;
  if (!bio) {
    SSL_free(ssl_);
    throw NetworkError("TLS: cannot set up a connection to " + peer_ + ": " + openssl_reason());
  }
  BIO_set_data(bio, reinterpret_cast<void*>(static_cast<std::intptr_t>(fd)));
  SSL_set_bio(ssl_, bio, bio);  // one reference, for both directions
  if (context_->is_server()) {
    SSL_set_accept_state(ssl_);
    return;
  }
  SSL_set_connect_state(ssl_);
  const bool ip = is_ip_address(host);
  if (!ip && !host.empty()) SSL_set_tlsext_host_name(ssl_, host.c_str());  // SNI takes names only
  if (!context_->ca_file().empty()) {
    X509_VERIFY_PARAM* p = SSL_get0_param(ssl_);
    const int ok = ip ? X509_VERIFY_PARAM_set1_ip_asc(p, host.c_str()) : X509_VERIFY_PARAM_set1_host(p, host.c_str(), 0);
    if (ok != 1) {
      SSL_free(ssl_);
      throw NetworkError("TLS: cannot check certificates for host '" + host + "': " + openssl_reason());
    }
  }
}

TlsConnection::~TlsConnection() { SSL_free(ssl_); }

void TlsConnection::close_notify() noexcept {
  if (!established_) return;
  (void)SSL_shutdown(ssl_);  // best effort: the socket closes next either way
  ERR_clear_error();
  established_ = false;
}

void TlsConnection::fail(const char* what, int ssl_error) {
  const int saved_errno = errno;
  const unsigned long e = ERR_peek_last_error();
  const std::string reason = openssl_reason();
  const std::string head = std::string("TLS ") + what + " with " + peer_ + " failed: ";
  if (ssl_error == SSL_ERROR_SSL && ERR_GET_REASON(e) == SSL_R_CERTIFICATE_VERIFY_FAILED) {
    const long v = SSL_get_verify_result(ssl_);
    std::string why = X509_verify_cert_error_string(v);
    if (v == X509_V_ERR_HOSTNAME_MISMATCH || v == X509_V_ERR_IP_ADDRESS_MISMATCH)
      why += " (the certificate is not for " + host_ + ")";
    throw CertificateError("TLS: the certificate of " + peer_ + " failed verification: " + why + " (checked against " +
                           context_->ca_file() + ")");
  }
  if (ssl_error == SSL_ERROR_SYSCALL && saved_errno != 0) throw NetworkError(head + std::strerror(saved_errno));
  // A peer that answers a ClientHello with something other than TLS: a plain qi server, most likely.
  const int r = ERR_GET_REASON(e);
  const bool not_tls = ssl_error == SSL_ERROR_SSL && (r == SSL_R_WRONG_VERSION_NUMBER || r == SSL_R_PACKET_LENGTH_TOO_LONG ||
                                                      r == SSL_R_HTTP_REQUEST ||
                                                      r == SSL_R_WRONG_SSL_VERSION || r == SSL_R_UNKNOWN_PROTOCOL);
  const char* hint = !not_tls ? "" : context_->is_server() ? " (the client does not speak TLS)" : " (the peer does not speak TLS: is it a tcp:// server?)";
  throw NetworkError(head + reason + hint);
}

namespace {

// The peer's end: TLS's close_notify, or the TCP connection closed without it.
bool is_eof(int ssl_error, int saved_errno) {
  if (ssl_error == SSL_ERROR_ZERO_RETURN) return true;
  if (ssl_error == SSL_ERROR_SYSCALL && saved_errno == 0) return true;
  return ssl_error == SSL_ERROR_SSL && ERR_GET_REASON(ERR_peek_last_error()) == SSL_R_UNEXPECTED_EOF_WHILE_READING;
}

}  // namespace

TlsWant TlsConnection::handshake() {
  if (established_) return TlsWant::Nothing;
  ERR_clear_error();
  errno = 0;
  const int rc = SSL_do_handshake(ssl_);
  if (rc == 1) {
    established_ = true;
    return TlsWant::Nothing;
  }
  const int err = SSL_get_error(ssl_, rc);
  if (err == SSL_ERROR_WANT_READ) return TlsWant::Read;
  if (err == SSL_ERROR_WANT_WRITE) return TlsWant::Write;
  if (is_eof(err, errno)) {
    ERR_clear_error();
    throw NetworkError("TLS handshake with " + peer_ + " failed: the peer closed the connection" +
                       (context_->is_server() ? "" : " (is it a tcp:// server, not tcps://?)"));
  }
  fail("handshake", err);
}

TlsIo TlsConnection::result_of(const char* what, int rc, std::size_t moved) {
  TlsIo io;
  if (rc == 1) {
    io.bytes = moved;
    return io;
  }
  const int saved_errno = errno;
  const int err = SSL_get_error(ssl_, rc);
  if (err == SSL_ERROR_WANT_READ) io.want = TlsWant::Read;
  else if (err == SSL_ERROR_WANT_WRITE) io.want = TlsWant::Write;
  // EPIPE: a write after the peer closed its end.
  else if (is_eof(err, saved_errno) || (err == SSL_ERROR_SYSCALL && saved_errno == EPIPE)) io.closed = true;
  else {
    errno = saved_errno;
    fail(what, err);
  }
  ERR_clear_error();
  return io;
}

TlsIo TlsConnection::read(char* buf, std::size_t n) {
  ERR_clear_error();
  errno = 0;
  std::size_t got = 0;
  const int rc = SSL_read_ex(ssl_, buf, n, &got);
  return result_of("read", rc, got);
}

TlsIo TlsConnection::write(const char* buf, std::size_t n) {
  ERR_clear_error();
  errno = 0;
  std::size_t put = 0;
  const int rc = SSL_write_ex(ssl_, buf, n, &put);
  return result_of("write", rc, put);
}

bool TlsConnection::pending() const { return SSL_pending(ssl_) > 0; }

}  // namespace anv1::nao
