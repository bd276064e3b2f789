// A small public-key infrastructure for DDS Security (OMG DDS-Security 1.1 builtin plugins as
// implemented by Cyclone DDS 0.10.2): two CAs (identity and permissions), one signed governance
// document, and per identity a certificate, a private key and a signed permissions document.
//
// Everything is done with the OpenSSL 3 library (libcrypto); no external commands are run.
// The only exception type that escapes the functions below is SecurityError (plus
// std::invalid_argument from ParseProtection); its message starts with the file concerned.

#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dcada::security {

/// Protection of user data on the wire.
enum class Protection { kOff, kSign, kEncrypt };

/// "off", "sign", "encrypt".
std::string_view ProtectionName(Protection p);

/// Inverse of ProtectionName; throws std::invalid_argument naming the allowed values.
Protection ParseProtection(std::string_view s);

/// Any problem with the security files. The message is "<path>: <what is wrong>".
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One identity (one process) and the topics it may publish and subscribe.
struct Grant {
  std::string name;                    ///< file-system name, e.g. "sim_server", "robot0"
  std::vector<std::string> publish;    ///< exact DDS topic names
  std::vector<std::string> subscribe;  ///< exact DDS topic names
};

struct PkiOptions {
  std::uint32_t domain = 0;  ///< the only domain id the governance and permissions allow
  Protection protection = Protection::kSign;  ///< kSign or kEncrypt (kOff is an error here)
  int valid_days = 30;       ///< identity certificates and permissions: valid from now - 1 hour
  int ca_valid_days = 3650;  ///< newly created CA certificates: valid from now - 1 hour
  std::string ca_prefix = "dcada";  ///< CA CNs: "<prefix> identity CA", "<prefix> permissions CA"
  /// Test hook: the time used as "now" when issuing certificates and permissions (e.g. in the
  /// past to produce expired files). Unset: the real current time.
  std::optional<std::chrono::system_clock::time_point> now;
};

/// Creates in `dir` (created if missing; files are written atomically: temp file + rename):
///   identity_ca.pem, identity_ca.key (0600), permissions_ca.pem, permissions_ca.key (0600),
///   governance.xml (unsigned, for people) and governance.p7s (S/MIME signed by the permissions
///   CA), and for each grant g: g.name/cert.pem, g.name/key.pem (0600), g.name/permissions.xml
///   (unsigned, for people), g.name/permissions.p7s (S/MIME signed by the permissions CA).
/// Keys are EC prime256v1. Identity certificate subjects are "CN=<g.name>,O=dcada"; the
/// permissions' <subject_name> is the RFC 2253 form Cyclone derives from the certificate
/// ("O=dcada,CN=<g.name>").
/// If `dir` already holds both CA certificates and their keys, the CAs are reused (so a
/// persistent PKI can be extended with new identities); if none of the four exists they are
/// created; a partial set is an error (nothing is overwritten). The governance is rewritten.
void InitSecurityDir(const std::filesystem::path& dir, const PkiOptions& options,
                     const std::vector<Grant>& grants);

/// Checks the files of identity `name` in `dir` before Cyclone uses them: every file exists and
/// parses; cert.pem is signed by identity_ca.pem and is within its validity period; key.pem
/// matches cert.pem; governance.p7s and name/permissions.p7s verify against permissions_ca.pem;
/// the permissions contain a grant for the certificate's subject whose validity covers now.
/// Throws SecurityError("<path>: <what is wrong>").
void CheckIdentity(const std::filesystem::path& dir, const std::string& name);

/// The Cyclone DDS participant QoS properties (name, value) for identity `name` in `dir`.
/// Paths are absolute "file:" URIs. The plugin library paths are absolute when the plugins are
/// found (next to the loaded libddsc, in its "libddsc0debian" subdirectory, or in the Debian
/// multiarch location), else the bare names that Cyclone resolves through the dynamic loader.
std::vector<std::pair<std::string, std::string>> ParticipantProperties(
    const std::filesystem::path& dir, const std::string& name);

/// SHA-256 of a byte string as 64 lowercase hex digits.
std::string Sha256Hex(std::string_view bytes);

/// The subject name of the identity certificate `cert_pem` in the form Cyclone's access control
/// compares with the permissions' <subject_name> (OpenSSL XN_FLAG_RFC2253). Exposed for tests.
std::string CertificateSubjectName(const std::filesystem::path& cert_pem);

}  // namespace dcada::security
