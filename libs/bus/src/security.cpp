// DDS Security identities on disk (docs/SECURITY.md): the layout `wmr security init` writes and
// the check every participant makes before handing the files to its vendor (whose own messages
// about a missing file are poor or absent).
#include <fnmatch.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <tinyxml2.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "internal.hpp"
#include "wmr/bus/participant.hpp"

namespace wmr::bus {

namespace {

std::string existing(const std::filesystem::path& p, std::string_view what,
                     const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) {
    throw std::invalid_argument("DDS Security: " + std::string(what) + " '" + p.string() +
                                "': no such file (make the folder with: tools/wmr security init " +
                                dir + " [--deployment FILE])");
  }
  return std::filesystem::absolute(p).lexically_normal().string();
}

bool valid_identity(std::string_view id) {
  if (id.empty() || id.size() > 64) return false;
  for (const char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return id.front() != '.';
}

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const noexcept { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "no detail";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

Bio open_bio(const std::string& path) {
  Bio b(BIO_new_file(path.c_str(), "r"));
  if (!b) throw std::invalid_argument("DDS Security: '" + path + "': cannot read");
  return b;
}

Cert read_cert(const std::string& path, std::string_view what) {
  auto b = open_bio(path);
  Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) {
    throw std::invalid_argument("DDS Security: " + std::string(what) + " '" + path +
                                "': not a PEM certificate (" + openssl_error() + ")");
  }
  return c;
}

std::string subject_rfc2253(X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

Store store_of(X509* ca) {
  Store s(X509_STORE_new());
  X509_STORE_add_cert(s.get(), ca);
  return s;
}

void verify_cert(X509* ca, X509* cert, const SecurityFiles& f) {
  auto store = store_of(ca);
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int err = X509_STORE_CTX_get_error(ctx.get());
    throw std::invalid_argument(
        "DDS Security: identity certificate '" + f.certificate + "' (" + subject_rfc2253(cert) +
        ") is refused against the identity CA '" + f.identity_ca +
        "': " + X509_verify_cert_error_string(err) +
        " (a certificate of another CA, or out of its validity: make it again with tools/wmr "
        "security init)");
  }
}

/// The signed text of an S/MIME document, verified against `ca`.
std::string verified_text(X509* ca, const std::string& path, std::string_view what,
                          const std::string& ca_path) {
  auto in = open_bio(path);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) {
    throw std::invalid_argument("DDS Security: " + std::string(what) + " '" + path +
                                "': not an S/MIME signed document (" + openssl_error() + ")");
  }
  auto store = store_of(ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    throw std::invalid_argument("DDS Security: " + std::string(what) + " '" + path +
                                "': its signature does not verify against the permissions CA '" +
                                ca_path + "' (" + openssl_error() +
                                "): it was changed after signing, or signed by another CA");
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

/// "2026-12-18T00:00:00" (the permissions' validity format, UTC) as seconds since the epoch.
std::time_t parse_utc(const char* text) {
  std::tm tm{};
  if (text == nullptr || ::strptime(text, "%Y-%m-%dT%H:%M:%S", &tm) == nullptr) return -1;
  return ::timegm(&tm);
}

std::vector<std::string> topics_of(const tinyxml2::XMLElement* rule, const char* what) {
  std::vector<std::string> out;
  for (const auto* e = rule->FirstChildElement(what); e != nullptr;
       e = e->NextSiblingElement(what)) {
    const auto* ts = e->FirstChildElement("topics");
    for (const auto* t = ts ? ts->FirstChildElement("topic") : nullptr; t != nullptr;
         t = t->NextSiblingElement("topic")) {
      if (t->GetText() != nullptr) out.emplace_back(t->GetText());
    }
  }
  return out;
}

void verify_grant(const std::string& xml, const std::string& subject, SecurityFiles& f) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw std::invalid_argument("DDS Security: signed permissions document '" + f.permissions +
                                "': malformed XML at line " + std::to_string(doc.ErrorLineNum()));
  }
  const auto* perms =
      doc.RootElement() ? doc.RootElement()->FirstChildElement("permissions") : nullptr;
  for (const auto* g = perms ? perms->FirstChildElement("grant") : nullptr; g != nullptr;
       g = g->NextSiblingElement("grant")) {
    const auto* s = g->FirstChildElement("subject_name");
    if (s == nullptr || s->GetText() == nullptr || subject != s->GetText()) continue;
    const auto* v = g->FirstChildElement("validity");
    const auto text_of = [v](const char* name) -> const char* {
      const auto* e = v != nullptr ? v->FirstChildElement(name) : nullptr;
      return e != nullptr ? e->GetText() : nullptr;
    };
    const auto nb = parse_utc(text_of("not_before"));
    const auto na = parse_utc(text_of("not_after"));
    const std::time_t now = std::time(nullptr);
    if (nb < 0 || na < 0 || now < nb || now > na) {
      throw std::invalid_argument("DDS Security: signed permissions document '" + f.permissions +
                                  "': the grant for " + subject +
                                  " is not valid now (validity not_before/not_after, UTC); make "
                                  "it again with tools/wmr security init");
    }
    for (const auto* r = g->FirstChildElement("allow_rule"); r != nullptr;
         r = r->NextSiblingElement("allow_rule")) {
      for (auto& t : topics_of(r, "publish")) f.publish.push_back(std::move(t));
      for (auto& t : topics_of(r, "subscribe")) f.subscribe.push_back(std::move(t));
    }
    return;
  }
  throw std::invalid_argument("DDS Security: signed permissions document '" + f.permissions +
                              "' has no grant for " + subject + ", the subject of '" +
                              f.certificate + "' (permissions of another identity?)");
}

}  // namespace

void verify_security_files(SecurityFiles& f) {
  auto ca = read_cert(f.identity_ca, "identity CA certificate");
  auto cert = read_cert(f.certificate, "identity certificate");
  verify_cert(ca.get(), cert.get(), f);
  {
    auto b = open_bio(f.private_key);
    Key key(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
    if (!key) {
      throw std::invalid_argument("DDS Security: private key '" + f.private_key +
                                  "': not an unencrypted PEM private key (" + openssl_error() +
                                  ")");
    }
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      throw std::invalid_argument("DDS Security: private key '" + f.private_key +
                                  "' does not belong to the certificate '" + f.certificate + "'");
    }
  }
  auto pca = f.permissions_ca == f.identity_ca ? std::move(ca)
                                               : read_cert(f.permissions_ca, "permissions CA");
  verified_text(pca.get(), f.governance, "signed governance document", f.permissions_ca);
  const std::string perms =
      verified_text(pca.get(), f.permissions, "signed permissions document", f.permissions_ca);
  verify_grant(perms, subject_rfc2253(cert.get()), f);
}

void check_permitted(const SecurityFiles& f, const std::string& topic, bool publish) {
  const auto& allowed = publish ? f.publish : f.subscribe;
  for (const auto& pattern : allowed) {
    if (::fnmatch(pattern.c_str(), topic.c_str(), 0) == 0) return;
  }
  std::string list;
  for (const auto& p : allowed) list += (list.empty() ? "" : ", ") + p;
  throw std::invalid_argument("DDS Security: identity '" + f.identity + "' may not " +
                              (publish ? "publish " : "subscribe to ") + "'" + topic +
                              "': its permissions '" + f.permissions + "' allow " +
                              (list.empty() ? std::string("none") : list) +
                              " (who may publish what: bus::kTopicTable, docs/SECURITY.md)");
}

namespace internal {
void check_permitted(const ResolvedOptions& o, const std::string& topic, bool publish) {
  if (!o.security) return;
  const char* vendor_only = std::getenv("WMR_SECURITY_VENDOR_ONLY");
  if (vendor_only != nullptr && std::string_view(vendor_only) == "1") return;
  bus::check_permitted(*o.security, topic, publish);
}
}  // namespace internal

SecurityFiles security_files(const std::string& dir, const std::string& identity) {
  if (!valid_identity(identity)) {
    throw std::invalid_argument("DDS Security identity '" + identity +
                                "': expected 1-64 characters of [A-Za-z0-9_.-] (a component's "
                                "name, e.g. controller; --identity or $WMR_IDENTITY)");
  }
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw std::invalid_argument("DDS Security folder '" + dir +
                                "': not a directory (make it with: tools/wmr security init " + dir +
                                " [--deployment FILE])");
  }
  const std::filesystem::path root(dir);
  const auto id_dir = root / "identities" / identity;
  if (!std::filesystem::is_directory(id_dir, ec)) {
    std::string known;
    for (const auto& e : std::filesystem::directory_iterator(root / "identities", ec)) {
      known += (known.empty() ? "" : ", ") + e.path().filename().string();
    }
    throw std::invalid_argument("DDS Security: no identity '" + identity + "' in '" + dir +
                                "/identities' (known: " + (known.empty() ? "none" : known) +
                                "); add it to the deployment and run tools/wmr security init " +
                                dir + " --deployment FILE again");
  }
  SecurityFiles f;
  f.identity_ca = existing(root / "ca.cert.pem", "identity CA certificate", dir);
  f.permissions_ca = f.identity_ca;
  f.governance = existing(root / "governance.p7s", "signed governance document", dir);
  f.certificate = existing(id_dir / "cert.pem", "identity certificate", dir);
  f.private_key = existing(id_dir / "key.pem", "private key", dir);
  f.permissions = existing(id_dir / "permissions.p7s", "signed permissions document", dir);
  f.identity = identity;
  verify_security_files(f);
  return f;
}

}  // namespace wmr::bus
