// Implementation notes (Cyclone DDS 0.10.2 builtin plugins, verified with check_cyclone):
//  * Access control compares the permissions' <subject_name> with the certificate subject
//    printed by X509_NAME_print_ex(..., XN_FLAG_RFC2253), attribute by attribute (split at
//    ',', '/' and '|', no whitespace trimming). We write exactly that RFC 2253 string.
//  * Signed documents are read with SMIME_read_PKCS7 and verified with PKCS7_verify(...,
//    PKCS7_TEXT) against the permissions CA only, so they must be signed with
//    PKCS7_DETACHED | PKCS7_TEXT (multipart/signed, "openssl smime -sign -text").
//  * PKCS7_verify checks the signer for the S/MIME signing purpose; the signer here is the
//    permissions CA certificate itself, so its keyUsage includes digitalSignature.

#include "common/security/pki.h"

#include <fcntl.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/ec.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>
#include <system_error>

#include "common/core/atomic_file.h"

namespace dcada::security {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// RAII for OpenSSL objects.

template <typename T, void (*Free)(T*)>
struct OsslDeleter {
  void operator()(T* p) const { Free(p); }
};
template <typename T, void (*Free)(T*)>
using OsslPtr = std::unique_ptr<T, OsslDeleter<T, Free>>;

using BioPtr = OsslPtr<BIO, BIO_free_all>;
using X509Ptr = OsslPtr<X509, X509_free>;
using PkeyPtr = OsslPtr<EVP_PKEY, EVP_PKEY_free>;
using Pkcs7Ptr = OsslPtr<PKCS7, PKCS7_free>;
using StorePtr = OsslPtr<X509_STORE, X509_STORE_free>;
using StoreCtxPtr = OsslPtr<X509_STORE_CTX, X509_STORE_CTX_free>;
using MdCtxPtr = OsslPtr<EVP_MD_CTX, EVP_MD_CTX_free>;
using BnPtr = OsslPtr<BIGNUM, BN_free>;
using ExtPtr = OsslPtr<X509_EXTENSION, X509_EXTENSION_free>;
using Asn1TimePtr = OsslPtr<ASN1_TIME, ASN1_TIME_free>;

// Frees memory returned by OpenSSL (OPENSSL_free is a macro).
struct OpensslStringDeleter {
  void operator()(char* p) const { OPENSSL_free(p); }
};

constexpr char kIdentityCaPem[] = "identity_ca.pem";
constexpr char kIdentityCaKey[] = "identity_ca.key";
constexpr char kPermissionsCaPem[] = "permissions_ca.pem";
constexpr char kPermissionsCaKey[] = "permissions_ca.key";
constexpr char kGovernanceXml[] = "governance.xml";
constexpr char kGovernanceP7s[] = "governance.p7s";
constexpr char kCertPem[] = "cert.pem";
constexpr char kKeyPem[] = "key.pem";
constexpr char kPermissionsXml[] = "permissions.xml";
constexpr char kPermissionsP7s[] = "permissions.p7s";
constexpr char kOrganization[] = "dcada";

// Drains the OpenSSL error queue into one string ("" if empty).
std::string OpensslErrors() {
  std::string out;
  unsigned long e;  // NOLINT(runtime/int): OpenSSL's type.
  while ((e = ERR_get_error()) != 0) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    if (!out.empty()) out += "; ";
    out += buf;
  }
  return out;
}

[[noreturn]] void Fail(const fs::path& path, const std::string& what) {
  throw SecurityError(path.string() + ": " + what);
}

// Fails with the OpenSSL error queue appended.
[[noreturn]] void FailSsl(const fs::path& path, const std::string& what) {
  std::string errors = OpensslErrors();
  Fail(path, errors.empty() ? what : what + " (" + errors + ")");
}

// ---------------------------------------------------------------------------------------------
// Files.

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) Fail(path, "read error");
  return ss.str();
}

// Writes `data` to `path` atomically (core::WriteFileAtomic), created with `mode`, so a key is
// never readable by others.
void WriteFileAtomic(const fs::path& path, std::string_view data, mode_t mode) {
  try {
    core::WriteFileAtomic(path, data, mode);
  } catch (const std::runtime_error& e) {
    throw SecurityError(e.what());
  }
}

void CreateDirs(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) Fail(dir, "cannot create directory: " + ec.message());
}

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

std::string BioContents(BIO* bio) {
  char* data = nullptr;
  long n = BIO_get_mem_data(bio, &data);  // NOLINT(runtime/int)
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

// A read-only memory BIO over `data` (which must outlive it).
BioPtr MemBio(const fs::path& path, std::string_view data) {
  BioPtr bio(BIO_new_mem_buf(data.data(), static_cast<int>(data.size())));
  if (!bio) FailSsl(path, "out of memory");
  return bio;
}

BioPtr NewMemBio(const fs::path& path) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  if (!bio) FailSsl(path, "out of memory");
  return bio;
}

// ---------------------------------------------------------------------------------------------
// PEM.

X509Ptr LoadCert(const fs::path& path) {
  std::string pem = ReadFile(path);
  BioPtr bio = MemBio(path, pem);
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) FailSsl(path, "not a PEM certificate");
  return cert;
}

PkeyPtr LoadKey(const fs::path& path) {
  std::string pem = ReadFile(path);
  BioPtr bio = MemBio(path, pem);
  PkeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) FailSsl(path, "not an unencrypted PEM private key");
  return key;
}

std::string CertToPem(const fs::path& path, X509* cert) {
  BioPtr bio = NewMemBio(path);
  if (PEM_write_bio_X509(bio.get(), cert) != 1) FailSsl(path, "cannot encode certificate");
  return BioContents(bio.get());
}

std::string KeyToPem(const fs::path& path, EVP_PKEY* key) {
  BioPtr bio = NewMemBio(path);
  if (PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr) != 1) {
    FailSsl(path, "cannot encode private key");
  }
  return BioContents(bio.get());
}

// ---------------------------------------------------------------------------------------------
// Keys and certificates.

PkeyPtr GenerateKey(const fs::path& path) {
  PkeyPtr key(EVP_EC_gen("prime256v1"));
  if (!key) FailSsl(path, "cannot generate EC prime256v1 key");
  return key;
}

void AddExtension(const fs::path& path, X509* cert, X509V3_CTX* ctx, int nid, const char* value) {
  ExtPtr ext(X509V3_EXT_conf_nid(nullptr, ctx, nid, value));
  if (!ext || X509_add_ext(cert, ext.get(), -1) != 1) {
    FailSsl(path, std::string("cannot add certificate extension ") + OBJ_nid2sn(nid));
  }
}

void AddNameEntry(const fs::path& path, X509_NAME* name, const char* field,
                  const std::string& value) {
  if (X509_NAME_add_entry_by_txt(name, field, MBSTRING_UTF8,
                                 reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1,
                                 0) != 1) {
    FailSsl(path, std::string("invalid certificate subject ") + field + "=" + value);
  }
}

// Creates a certificate for `key` with subject CN=<cn>,O=dcada. If `issuer` is null it is
// self-signed (a CA); otherwise it is an end-entity certificate signed by issuer/issuer_key.
X509Ptr MakeCert(const fs::path& path, const std::string& cn, EVP_PKEY* key, X509* issuer,
                 EVP_PKEY* issuer_key, std::time_t now, int valid_days) {
  X509Ptr cert(X509_new());
  if (!cert) FailSsl(path, "out of memory");
  const bool is_ca = issuer == nullptr;
  if (X509_set_version(cert.get(), 2) != 1) FailSsl(path, "cannot set certificate version");

  // A random positive 127-bit serial number.
  BnPtr serial(BN_new());
  if (!serial || BN_rand(serial.get(), 127, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY) != 1 ||
      BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(cert.get())) == nullptr) {
    FailSsl(path, "cannot create serial number");
  }

  std::time_t t = now;
  if (X509_time_adj_ex(X509_getm_notBefore(cert.get()), 0, -3600, &t) == nullptr ||
      X509_time_adj_ex(X509_getm_notAfter(cert.get()), valid_days, 0, &t) == nullptr) {
    FailSsl(path, "cannot set certificate validity");
  }

  X509_NAME* subject = X509_get_subject_name(cert.get());
  AddNameEntry(path, subject, "CN", cn);
  AddNameEntry(path, subject, "O", kOrganization);
  if (X509_set_issuer_name(cert.get(), is_ca ? subject : X509_get_subject_name(issuer)) != 1 ||
      X509_set_pubkey(cert.get(), key) != 1) {
    FailSsl(path, "cannot set certificate issuer/key");
  }

  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, is_ca ? cert.get() : issuer, cert.get(), nullptr, nullptr, 0);
  if (is_ca) {
    AddExtension(path, cert.get(), &ctx, NID_basic_constraints, "critical,CA:TRUE");
    // digitalSignature: the permissions CA signs the S/MIME documents itself.
    AddExtension(path, cert.get(), &ctx, NID_key_usage,
                 "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    AddExtension(path, cert.get(), &ctx, NID_basic_constraints, "critical,CA:FALSE");
    AddExtension(path, cert.get(), &ctx, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  AddExtension(path, cert.get(), &ctx, NID_subject_key_identifier, "hash");
  AddExtension(path, cert.get(), &ctx, NID_authority_key_identifier, "keyid:always");

  if (X509_sign(cert.get(), is_ca ? key : issuer_key, EVP_sha256()) <= 0) {
    FailSsl(path, "cannot sign certificate");
  }
  return cert;
}

std::string SubjectName(const fs::path& path, X509* cert) {
  BioPtr bio = NewMemBio(path);
  if (X509_NAME_print_ex(bio.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253) < 0) {
    FailSsl(path, "cannot print certificate subject");
  }
  return BioContents(bio.get());
}

std::string Asn1TimeString(const ASN1_TIME* t) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  if (!bio || ASN1_TIME_print_ex(bio.get(), t, ASN1_DTFLGS_ISO8601) != 1) return "?";
  return BioContents(bio.get());
}

// ---------------------------------------------------------------------------------------------
// S/MIME.

// Signs `text` as "openssl smime -sign -text" does: detached, text/plain canonicalised,
// multipart/signed S/MIME output.
std::string SmimeSign(const fs::path& path, const std::string& text, X509* cert, EVP_PKEY* key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  BioPtr in = MemBio(path, text);
  Pkcs7Ptr p7(PKCS7_sign(cert, key, nullptr, in.get(), flags));
  if (!p7) FailSsl(path, "cannot sign");
  BioPtr out = NewMemBio(path);
  if (SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) != 1) {
    FailSsl(path, "cannot write S/MIME");
  }
  return BioContents(out.get());
}

// Verifies an S/MIME document as Cyclone does (the CA is the only trust anchor) and returns
// the signed content.
std::string SmimeVerify(const fs::path& path, X509* ca, const fs::path& ca_path) {
  std::string data = ReadFile(path);
  BioPtr in = MemBio(path, data);
  BIO* content_raw = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &content_raw));
  BioPtr content(content_raw);
  if (!p7) FailSsl(path, "not an S/MIME signed document");
  if (!content) Fail(path, "S/MIME document is not detached multipart/signed");
  StorePtr store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1) FailSsl(path, "out of memory");
  BioPtr out = NewMemBio(path);
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    FailSsl(path, "signature does not verify against " + ca_path.string());
  }
  return BioContents(out.get());
}

// ---------------------------------------------------------------------------------------------
// XML.

std::string XmlEscape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string XmlUnescape(std::string_view s) {
  static const std::pair<std::string_view, char> kEntities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    bool done = false;
    if (s[i] == '&') {
      for (const auto& [entity, c] : kEntities) {
        if (s.substr(i, entity.size()) == entity) {
          out += c;
          i += entity.size();
          done = true;
          break;
        }
      }
    }
    if (!done) out += s[i++];
  }
  return out;
}

// The trimmed, unescaped text of every <tag>...</tag> in `xml`, in order (no nesting).
std::vector<std::string> XmlElements(std::string_view xml, const std::string& tag) {
  std::vector<std::string> out;
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  std::size_t pos = 0;
  while ((pos = xml.find(open, pos)) != std::string_view::npos) {
    std::size_t start = pos + open.size();
    std::size_t end = xml.find(close, start);
    if (end == std::string_view::npos) break;
    std::string_view v = xml.substr(start, end - start);
    while (!v.empty() && std::isspace(static_cast<unsigned char>(v.front()))) v.remove_prefix(1);
    while (!v.empty() && std::isspace(static_cast<unsigned char>(v.back()))) v.remove_suffix(1);
    out.push_back(XmlUnescape(v));
    pos = end + close.size();
  }
  return out;
}

// "YYYY-MM-DDTHH:MM:SSZ" (UTC).
std::string XmlDate(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Parses an xs:dateTime "YYYY-MM-DDTHH:MM:SS[.fff][Z|(+|-)HH:MM]" (no zone: UTC, as Cyclone).
std::optional<std::time_t> ParseXmlDate(const std::string& s) {
  std::tm tm{};
  int consumed = 0;
  if (std::sscanf(s.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%n", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                  &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &consumed) != 6) {
    return std::nullopt;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  std::time_t t = timegm(&tm);
  std::string_view rest(s.c_str() + consumed);
  if (!rest.empty() && rest.front() == '.') {
    rest.remove_prefix(1);
    while (!rest.empty() && std::isdigit(static_cast<unsigned char>(rest.front()))) {
      rest.remove_prefix(1);
    }
  }
  if (rest.empty() || rest == "Z") return t;
  int hh = 0, mm = 0;
  char sign = rest.front();
  if ((sign != '+' && sign != '-') ||
      std::sscanf(std::string(rest.substr(1)).c_str(), "%2d:%2d", &hh, &mm) != 2) {
    return std::nullopt;
  }
  const std::time_t offset = hh * 3600 + mm * 60;
  return sign == '+' ? t - offset : t + offset;
}

// Attribute-wise subject comparison, as Cyclone's ac_check_subjects_are_equal: every
// NAME=value of the certificate subject must appear with the same value in the permissions'.
bool SubjectsEqual(const std::string& permissions_sn, const std::string& identity_sn) {
  auto split = [](const std::string& s, bool skip_empty,
                  std::vector<std::pair<std::string, std::string>>* out) {
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t end = s.find_first_of(",/|", start);
      if (end == std::string::npos) end = s.size();
      std::string tok = s.substr(start, end - start);
      start = end + 1;
      if (tok.empty() && skip_empty) continue;
      std::size_t eq = tok.find('=');
      if (eq == std::string::npos) return false;
      out->emplace_back(tok.substr(0, eq), tok.substr(eq + 1));
    }
    return true;
  };
  std::vector<std::pair<std::string, std::string>> perm, ident;
  if (!split(permissions_sn, true, &perm) || !split(identity_sn, false, &ident)) return false;
  for (const auto& [name, value] : ident) {
    bool found = false;
    for (const auto& [pname, pvalue] : perm) {
      if (pname == name) {
        found = pvalue == value;  // first property with that name counts
        break;
      }
    }
    if (!found) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Documents.

constexpr char kXmlHeader[] = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
constexpr char kXsi[] = "http://www.w3.org/2001/XMLSchema-instance";
constexpr char kSchemaBase[] = "http://www.omg.org/spec/DDS-SECURITY/20170901/";

std::string GovernanceXml(const PkiOptions& o) {
  const char* kind = o.protection == Protection::kEncrypt ? "ENCRYPT" : "SIGN";
  std::ostringstream x;
  x << kXmlHeader << "<dds xmlns:xsi=\"" << kXsi << "\" xsi:noNamespaceSchemaLocation=\""
    << kSchemaBase << "omg_shared_ca_governance.xsd\">\n"
    << "  <domain_access_rules>\n"
    << "    <domain_rule>\n"
    << "      <domains>\n"
    << "        <id>" << o.domain << "</id>\n"
    << "      </domains>\n"
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>NONE</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>NONE</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n"
    << "        <topic_rule>\n"
    << "          <topic_expression>*</topic_expression>\n"
    << "          <enable_discovery_protection>false</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>false</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    << "          <metadata_protection_kind>" << kind << "</metadata_protection_kind>\n"
    << "          <data_protection_kind>" << kind << "</data_protection_kind>\n"
    << "        </topic_rule>\n"
    << "      </topic_access_rules>\n"
    << "    </domain_rule>\n"
    << "  </domain_access_rules>\n"
    << "</dds>\n";
  return x.str();
}

void TopicList(std::ostringstream& x, const char* element, const std::vector<std::string>& t) {
  if (t.empty()) return;
  x << "        <" << element << ">\n          <topics>\n";
  for (const auto& topic : t) x << "            <topic>" << XmlEscape(topic) << "</topic>\n";
  x << "          </topics>\n        </" << element << ">\n";
}

std::string PermissionsXml(const PkiOptions& o, const Grant& g, const std::string& subject,
                           std::time_t not_before, std::time_t not_after) {
  std::ostringstream x;
  x << kXmlHeader << "<dds xmlns:xsi=\"" << kXsi << "\" xsi:noNamespaceSchemaLocation=\""
    << kSchemaBase << "omg_shared_ca_permissions.xsd\">\n"
    << "  <permissions>\n"
    << "    <grant name=\"" << XmlEscape(g.name) << "\">\n"
    << "      <subject_name>" << XmlEscape(subject) << "</subject_name>\n"
    << "      <validity>\n"
    << "        <not_before>" << XmlDate(not_before) << "</not_before>\n"
    << "        <not_after>" << XmlDate(not_after) << "</not_after>\n"
    << "      </validity>\n"
    << "      <allow_rule>\n"
    << "        <domains>\n"
    << "          <id>" << o.domain << "</id>\n"
    << "        </domains>\n";
  TopicList(x, "publish", g.publish);
  TopicList(x, "subscribe", g.subscribe);
  x << "      </allow_rule>\n"
    << "      <default>DENY</default>\n"
    << "    </grant>\n"
    << "  </permissions>\n"
    << "</dds>\n";
  return x.str();
}

struct Ca {
  X509Ptr cert;
  PkeyPtr key;
};

// Loads a CA (cert + key, which must match) or creates and writes a new one.
Ca LoadOrCreateCa(const fs::path& dir, const char* pem_name, const char* key_name,
                  const std::string& cn, std::time_t now, int valid_days, bool create) {
  const fs::path pem = dir / pem_name, key_path = dir / key_name;
  Ca ca;
  if (!create) {
    ca.cert = LoadCert(pem);
    ca.key = LoadKey(key_path);
    if (X509_check_private_key(ca.cert.get(), ca.key.get()) != 1) {
      FailSsl(key_path, std::string("does not match ") + pem_name);
    }
    return ca;
  }
  ca.key = GenerateKey(key_path);
  ca.cert = MakeCert(pem, cn, ca.key.get(), nullptr, nullptr, now, valid_days);
  WriteFileAtomic(key_path, KeyToPem(key_path, ca.key.get()), 0600);
  WriteFileAtomic(pem, CertToPem(pem, ca.cert.get()), 0644);
  return ca;
}

// Validates a file-system name for an identity (one path component).
void CheckGrantName(const fs::path& dir, const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find_first_of(",/|=+\\\"<>;") != std::string::npos) {
    Fail(dir / name, "invalid identity name \"" + name + "\"");
  }
}

// Directory of the loaded libddsc (if any) for the plugin search.
int FindDdsc(struct dl_phdr_info* info, size_t, void* data) {
  if (info->dlpi_name == nullptr || info->dlpi_name[0] == '\0') return 0;
  fs::path p(info->dlpi_name);
  if (p.filename().string().rfind("libddsc.so", 0) == 0) {
    *static_cast<fs::path*>(data) = p.parent_path();
    return 1;
  }
  return 0;
}

// The value for dds.sec.<x>.library.path: an absolute path when the plugin file is found, else
// the bare name (resolved by Cyclone as lib<name>.so through the dynamic loader).
std::string PluginPath(const std::string& base) {
  std::vector<fs::path> dirs;
  fs::path ddsc_dir;
  dl_iterate_phdr(FindDdsc, &ddsc_dir);
  if (!ddsc_dir.empty()) {
    dirs.push_back(ddsc_dir / "libddsc0debian");
    dirs.push_back(ddsc_dir);
  }
#if defined(__x86_64__)
  dirs.emplace_back("/usr/lib/x86_64-linux-gnu/libddsc0debian");
#elif defined(__aarch64__)
  dirs.emplace_back("/usr/lib/aarch64-linux-gnu/libddsc0debian");
#endif
  const std::string file = "lib" + base + ".so";
  for (const auto& d : dirs) {
    std::error_code ec;
    fs::path candidate = d / file;
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  }
  return base;
}

std::string FileUri(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  return "file:" + (ec ? p : abs.lexically_normal()).string();
}

}  // namespace

// -----------------------------------------------------------------------------------------------

std::string_view ProtectionName(Protection p) {
  switch (p) {
    case Protection::kOff:
      return "off";
    case Protection::kSign:
      return "sign";
    case Protection::kEncrypt:
      return "encrypt";
  }
  return "?";
}

Protection ParseProtection(std::string_view s) {
  if (s == "off") return Protection::kOff;
  if (s == "sign") return Protection::kSign;
  if (s == "encrypt") return Protection::kEncrypt;
  throw std::invalid_argument("invalid protection \"" + std::string(s) +
                              "\" (allowed: off, sign, encrypt)");
}

std::string Sha256Hex(std::string_view bytes) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), md, &len, EVP_sha256(), nullptr) != 1) {
    throw SecurityError("sha256: " + OpensslErrors());
  }
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * len);
  for (unsigned int i = 0; i < len; ++i) {
    out += kHex[md[i] >> 4];
    out += kHex[md[i] & 0xf];
  }
  return out;
}

std::string CertificateSubjectName(const fs::path& cert_pem) {
  X509Ptr cert = LoadCert(cert_pem);
  return SubjectName(cert_pem, cert.get());
}

void InitSecurityDir(const fs::path& dir, const PkiOptions& options,
                     const std::vector<Grant>& grants) {
  if (options.protection == Protection::kOff) {
    Fail(dir, "protection \"off\" needs no security files");
  }
  if (options.valid_days <= 0 || options.ca_valid_days <= 0) {
    Fail(dir, "valid_days and ca_valid_days must be positive");
  }
  for (const auto& g : grants) CheckGrantName(dir, g.name);
  CreateDirs(dir);
  const std::time_t now =
      std::chrono::system_clock::to_time_t(options.now.value_or(std::chrono::system_clock::now()));

  // Reuse the CAs when all four files exist; create them when none does.
  const char* ca_files[] = {kIdentityCaPem, kIdentityCaKey, kPermissionsCaPem, kPermissionsCaKey};
  int present = 0;
  for (const char* f : ca_files) present += Exists(dir / f) ? 1 : 0;
  if (present != 0 && present != 4) {
    for (const char* f : ca_files) {
      if (!Exists(dir / f)) Fail(dir / f, "missing while other CA files exist (not overwriting)");
    }
  }
  const bool create = present == 0;
  Ca identity_ca =
      LoadOrCreateCa(dir, kIdentityCaPem, kIdentityCaKey, options.ca_prefix + " identity CA", now,
                     options.ca_valid_days, create);
  Ca permissions_ca =
      LoadOrCreateCa(dir, kPermissionsCaPem, kPermissionsCaKey,
                     options.ca_prefix + " permissions CA", now, options.ca_valid_days, create);

  const std::string governance = GovernanceXml(options);
  WriteFileAtomic(dir / kGovernanceXml, governance, 0644);
  WriteFileAtomic(dir / kGovernanceP7s,
                  SmimeSign(dir / kGovernanceP7s, governance, permissions_ca.cert.get(),
                            permissions_ca.key.get()),
                  0644);

  for (const auto& g : grants) {
    const fs::path sub = dir / g.name;
    CreateDirs(sub);
    PkeyPtr key = GenerateKey(sub / kKeyPem);
    X509Ptr cert = MakeCert(sub / kCertPem, g.name, key.get(), identity_ca.cert.get(),
                            identity_ca.key.get(), now, options.valid_days);
    const std::string subject = SubjectName(sub / kCertPem, cert.get());
    const std::string permissions =
        PermissionsXml(options, g, subject, now - 3600,
                       now + static_cast<std::time_t>(options.valid_days) * 86400);
    const std::string signed_permissions = SmimeSign(
        sub / kPermissionsP7s, permissions, permissions_ca.cert.get(), permissions_ca.key.get());
    WriteFileAtomic(sub / kKeyPem, KeyToPem(sub / kKeyPem, key.get()), 0600);
    WriteFileAtomic(sub / kCertPem, CertToPem(sub / kCertPem, cert.get()), 0644);
    WriteFileAtomic(sub / kPermissionsXml, permissions, 0644);
    WriteFileAtomic(sub / kPermissionsP7s, signed_permissions, 0644);
  }
}

void CheckIdentity(const fs::path& dir, const std::string& name) {
  CheckGrantName(dir, name);
  const fs::path sub = dir / name;
  const fs::path ca_pem = dir / kIdentityCaPem, perm_ca_pem = dir / kPermissionsCaPem;
  const fs::path cert_pem = sub / kCertPem, key_pem = sub / kKeyPem;
  const fs::path governance = dir / kGovernanceP7s, permissions = sub / kPermissionsP7s;

  X509Ptr ca = LoadCert(ca_pem);
  X509Ptr perm_ca = LoadCert(perm_ca_pem);
  X509Ptr cert = LoadCert(cert_pem);
  PkeyPtr key = LoadKey(key_pem);

  // Validity of the certificate, with the dates in the message.
  if (X509_cmp_current_time(X509_get0_notAfter(cert.get())) <= 0) {
    Fail(cert_pem, "certificate expired on " + Asn1TimeString(X509_get0_notAfter(cert.get())));
  }
  if (X509_cmp_current_time(X509_get0_notBefore(cert.get())) >= 0) {
    Fail(cert_pem,
         "certificate not valid before " + Asn1TimeString(X509_get0_notBefore(cert.get())));
  }

  // Chain: cert.pem must be issued by identity_ca.pem (the only trust anchor).
  {
    StorePtr store(X509_STORE_new());
    StoreCtxPtr ctx(X509_STORE_CTX_new());
    if (!store || !ctx || X509_STORE_add_cert(store.get(), ca.get()) != 1 ||
        X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr) != 1) {
      FailSsl(cert_pem, "out of memory");
    }
    if (X509_verify_cert(ctx.get()) != 1) {
      const int err = X509_STORE_CTX_get_error(ctx.get());
      const bool ca_at_fault = X509_STORE_CTX_get_error_depth(ctx.get()) > 0;
      OpensslErrors();  // clear the queue
      const std::string reason = X509_verify_cert_error_string(err);
      if (err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY ||
          err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT || err == X509_V_ERR_CERT_SIGNATURE_FAILURE) {
        Fail(cert_pem, "certificate is not issued by " + ca_pem.string() + " (" + reason + ")");
      }
      Fail(ca_at_fault ? ca_pem : cert_pem,
           reason + " (verifying " + cert_pem.string() + " against " + ca_pem.string() + ")");
    }
  }

  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    OpensslErrors();
    Fail(key_pem, "private key does not match " + cert_pem.string());
  }

  SmimeVerify(governance, perm_ca.get(), perm_ca_pem);
  const std::string doc = SmimeVerify(permissions, perm_ca.get(), perm_ca_pem);

  // The grant for this certificate's subject and its validity.
  const std::string subject = SubjectName(cert_pem, cert.get());
  const std::vector<std::string> subjects = XmlElements(doc, "subject_name");
  const std::vector<std::string> not_before = XmlElements(doc, "not_before");
  const std::vector<std::string> not_after = XmlElements(doc, "not_after");
  if (subjects.empty() || subjects.size() != not_before.size() ||
      subjects.size() != not_after.size()) {
    Fail(permissions, "no grant with <subject_name> and <validity>");
  }
  const std::time_t now = std::time(nullptr);
  for (std::size_t i = 0; i < subjects.size(); ++i) {
    if (!SubjectsEqual(subjects[i], subject)) continue;
    const auto nb = ParseXmlDate(not_before[i]), na = ParseXmlDate(not_after[i]);
    if (!nb || !na) Fail(permissions, "invalid validity date in grant for " + subject);
    if (now < *nb) Fail(permissions, "permissions not valid before " + not_before[i]);
    if (now >= *na) Fail(permissions, "permissions expired on " + not_after[i]);
    return;
  }
  Fail(permissions, "no grant for certificate subject \"" + subject + "\" of " + cert_pem.string());
}

std::vector<std::pair<std::string, std::string>> ParticipantProperties(const fs::path& dir,
                                                                       const std::string& name) {
  const fs::path sub = dir / name;
  return {
      {"dds.sec.auth.library.path", PluginPath("dds_security_auth")},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.crypto.library.path", PluginPath("dds_security_crypto")},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
      {"dds.sec.access.library.path", PluginPath("dds_security_ac")},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.auth.identity_ca", FileUri(dir / kIdentityCaPem)},
      {"dds.sec.auth.identity_certificate", FileUri(sub / kCertPem)},
      {"dds.sec.auth.private_key", FileUri(sub / kKeyPem)},
      {"dds.sec.access.permissions_ca", FileUri(dir / kPermissionsCaPem)},
      {"dds.sec.access.governance", FileUri(dir / kGovernanceP7s)},
      {"dds.sec.access.permissions", FileUri(sub / kPermissionsP7s)},
  };
}

}  // namespace dcada::security
