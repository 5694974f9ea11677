#pragma once
// Certificates for the tcps:// tests, generated when a test asks (no key is committed): a test CA and,
// in a fresh temporary folder, PEM files of
//   ca.pem                    the test CA (CA:TRUE), which signed server.pem and other_name.pem
//   server.pem / server.key   a server certificate for IP 127.0.0.1 and DNS localhost
//   self_signed.pem / .key    a self-signed certificate for the same names (no CA vouches for it)
//   other_name.pem / .key     a server certificate of the test CA for robot.example only
//   other_ca.pem              another CA, which signed none of these
// EC P-256 keys: generating them takes milliseconds. The folder goes with the object.
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace anv1::test {

class TestCertificates {
 public:
  TestCertificates() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "anv1-tls-XXXXXX").string();
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (!::mkdtemp(buf.data())) throw std::runtime_error("mkdtemp failed");
    dir_ = buf.data();
    Pair ca = make("anv1 test CA", "", nullptr, true);
    save(ca, "ca");
    save(make("127.0.0.1", "IP:127.0.0.1,DNS:localhost", &ca, false), "server");
    save(make("127.0.0.1", "IP:127.0.0.1,DNS:localhost", nullptr, false), "self_signed");
    save(make("robot.example", "DNS:robot.example", &ca, false), "other_name");
    save(make("another CA", "", nullptr, true), "other_ca");
  }
  ~TestCertificates() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TestCertificates(const TestCertificates&) = delete;
  TestCertificates& operator=(const TestCertificates&) = delete;

  /// `name`.pem or, with key, `name`.key in the folder.
  std::string pem(const std::string& name) const { return (dir_ / (name + ".pem")).string(); }
  std::string key(const std::string& name) const { return (dir_ / (name + ".key")).string(); }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  struct Pair {
    std::unique_ptr<EVP_PKEY, decltype(&EVP_PKEY_free)> key{nullptr, EVP_PKEY_free};
    std::unique_ptr<X509, decltype(&X509_free)> cert{nullptr, X509_free};
  };

  static void check(bool ok, const char* what) {
    if (!ok) throw std::runtime_error(std::string("test certificate: ") + what + " failed");
  }

  static void add_ext(X509* x, X509V3_CTX* ctx, int nid, const std::string& value) {
    X509_EXTENSION* e = X509V3_EXT_conf_nid(nullptr, ctx, nid, value.c_str());
    check(e != nullptr, "X509V3_EXT_conf_nid");
    X509_add_ext(x, e, -1);
    X509_EXTENSION_free(e);
  }

  // A certificate for `cn` (and `san`, when not empty) signed by `issuer`, or by itself when null.
  static Pair make(const std::string& cn, const std::string& san, const Pair* issuer, bool is_ca) {
    static long serial = 1;
    Pair p;
    p.key.reset(EVP_EC_gen("P-256"));
    check(p.key != nullptr, "EVP_EC_gen");
    p.cert.reset(X509_new());
    X509* x = p.cert.get();
    X509_set_version(x, 2);
    ASN1_INTEGER_set(X509_get_serialNumber(x), serial++);
    X509_gmtime_adj(X509_getm_notBefore(x), -3600);
    X509_gmtime_adj(X509_getm_notAfter(x), 7 * 86400);
    X509_set_pubkey(x, p.key.get());
    X509_NAME* name = X509_get_subject_name(x);
    X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0);
    X509* signer = issuer ? issuer->cert.get() : x;
    X509_set_issuer_name(x, X509_get_subject_name(signer));
    X509V3_CTX ctx;
    X509V3_set_ctx_nodb(&ctx);
    X509V3_set_ctx(&ctx, signer, x, nullptr, nullptr, 0);
    add_ext(x, &ctx, NID_basic_constraints, is_ca ? "critical,CA:TRUE" : "CA:FALSE");
    if (is_ca) add_ext(x, &ctx, NID_key_usage, "critical,keyCertSign,cRLSign");
    add_ext(x, &ctx, NID_subject_key_identifier, "hash");
    if (!san.empty()) add_ext(x, &ctx, NID_subject_alt_name, san);
    check(X509_sign(x, issuer ? issuer->key.get() : p.key.get(), EVP_sha256()) > 0, "X509_sign");
    return p;
  }

  void save(const Pair& p, const std::string& name) const {
    FILE* f = std::fopen(pem(name).c_str(), "w");
    check(f && PEM_write_X509(f, p.cert.get()) == 1, "writing a certificate");
    std::fclose(f);
    FILE* k = std::fopen(key(name).c_str(), "w");
    check(k && PEM_write_PrivateKey(k, p.key.get(), nullptr, nullptr, 0, nullptr, nullptr) == 1, "writing a key");
    std::fclose(k);
  }

  std::filesystem::path dir_;
};

}  // namespace anv1::test
