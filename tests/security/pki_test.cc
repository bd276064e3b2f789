// the DDS Security files: made with OpenSSL, checked before Cyclone sees them
#include "common/security/pki.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace dcada::security {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Write(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << s;
}

// Runs `f` and returns the SecurityError message ("" if nothing was thrown).
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const SecurityError& e) {
    return e.what();
  }
  return "";
}

const std::vector<Grant>& TestGrants() {
  static const std::vector<Grant> grants = {
      {"sim_server", {"t_a", "rt/weird&<topic>"}, {"t_b"}},
      {"robot0", {"t_b"}, {"t_a"}},
      {"robot1", {}, {"t_a"}},
  };
  return grants;
}

class PkiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/pki_test.XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    root_ = tmpl;
    dir_ = root_ / "sec";
    options_.domain = 217;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  fs::path root_, dir_;
  PkiOptions options_;
};

TEST(ProtectionTest, NamesRoundTrip) {
  for (Protection p : {Protection::kOff, Protection::kSign, Protection::kEncrypt}) {
    EXPECT_EQ(ParseProtection(ProtectionName(p)), p);
  }
  EXPECT_EQ(ProtectionName(Protection::kEncrypt), "encrypt");
  try {
    ParseProtection("signed");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("off, sign, encrypt"), std::string::npos) << e.what();
  }
}

TEST(Sha256Test, KnownVectors) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex(std::string("a\0b", 3)).size(), 64u);
}

TEST_F(PkiTest, CreatesAllFilesWithKeyModes) {
  InitSecurityDir(dir_, options_, TestGrants());
  for (const char* f : {"identity_ca.pem", "identity_ca.key", "permissions_ca.pem",
                        "permissions_ca.key", "governance.xml", "governance.p7s"}) {
    EXPECT_TRUE(fs::is_regular_file(dir_ / f)) << f;
  }
  auto mode = [](const fs::path& p) {
    struct stat st {};
    EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
    return st.st_mode & 0777;
  };
  EXPECT_EQ(mode(dir_ / "identity_ca.key"), 0600u);
  EXPECT_EQ(mode(dir_ / "permissions_ca.key"), 0600u);
  for (const auto& g : TestGrants()) {
    for (const char* f : {"cert.pem", "key.pem", "permissions.xml", "permissions.p7s"}) {
      EXPECT_TRUE(fs::is_regular_file(dir_ / g.name / f)) << g.name << "/" << f;
    }
    EXPECT_EQ(mode(dir_ / g.name / "key.pem"), 0600u) << g.name;
  }
  // No temporary files left behind.
  for (const auto& e : fs::recursive_directory_iterator(dir_)) {
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  }

  const std::string gov = Read(dir_ / "governance.xml");
  EXPECT_NE(gov.find("<id>217</id>"), std::string::npos);
  EXPECT_NE(gov.find("<data_protection_kind>SIGN</data_protection_kind>"), std::string::npos);
  EXPECT_NE(gov.find("<rtps_protection_kind>NONE</rtps_protection_kind>"), std::string::npos);
  const std::string p7s = Read(dir_ / "governance.p7s");
  EXPECT_NE(p7s.find("multipart/signed"), std::string::npos);
  EXPECT_NE(p7s.find("Content-Type: text/plain"), std::string::npos);

  const std::string perm = Read(dir_ / "sim_server" / "permissions.xml");
  EXPECT_NE(perm.find("<topic>t_a</topic>"), std::string::npos);
  EXPECT_NE(perm.find("<topic>rt/weird&amp;&lt;topic&gt;</topic>"), std::string::npos);
  EXPECT_NE(perm.find("<default>DENY</default>"), std::string::npos);
  // robot1 has no publish topics: no <publish> element.
  EXPECT_EQ(Read(dir_ / "robot1" / "permissions.xml").find("<publish>"), std::string::npos);
}

TEST_F(PkiTest, EncryptGovernance) {
  options_.protection = Protection::kEncrypt;
  InitSecurityDir(dir_, options_, TestGrants());
  const std::string gov = Read(dir_ / "governance.xml");
  EXPECT_NE(gov.find("<data_protection_kind>ENCRYPT</data_protection_kind>"), std::string::npos);
  EXPECT_NE(gov.find("<metadata_protection_kind>ENCRYPT</metadata_protection_kind>"),
            std::string::npos);
  EXPECT_NO_THROW(CheckIdentity(dir_, "robot0"));
}

TEST_F(PkiTest, ProtectionOffIsAnError) {
  options_.protection = Protection::kOff;
  EXPECT_NE(ErrorOf([&] { InitSecurityDir(dir_, options_, TestGrants()); }), "");
}

TEST_F(PkiTest, InvalidGrantNameIsAnError) {
  const std::string msg = ErrorOf([&] { InitSecurityDir(dir_, options_, {{"../x", {}, {}}}); });
  EXPECT_NE(msg.find("invalid identity name"), std::string::npos) << msg;
}

TEST_F(PkiTest, SubjectNameMatchesPermissions) {
  InitSecurityDir(dir_, options_, TestGrants());
  const std::string subject = CertificateSubjectName(dir_ / "robot0" / "cert.pem");
  EXPECT_EQ(subject, "O=dcada,CN=robot0");
  EXPECT_NE(Read(dir_ / "robot0" / "permissions.xml")
                .find("<subject_name>O=dcada,CN=robot0</subject_name>"),
            std::string::npos);
}

TEST_F(PkiTest, CheckIdentityPassesOnFreshFiles) {
  InitSecurityDir(dir_, options_, TestGrants());
  for (const auto& g : TestGrants()) EXPECT_NO_THROW(CheckIdentity(dir_, g.name)) << g.name;
}

TEST_F(PkiTest, CertificateFromAnotherCa) {
  InitSecurityDir(dir_, options_, TestGrants());
  const fs::path other = root_ / "other";
  InitSecurityDir(other, options_, TestGrants());
  ASSERT_NE(Read(dir_ / "identity_ca.pem"), Read(other / "identity_ca.pem"));
  for (const char* f : {"cert.pem", "key.pem"}) {
    fs::copy_file(other / "robot0" / f, dir_ / "robot0" / f, fs::copy_options::overwrite_existing);
  }
  const std::string msg = ErrorOf([&] { CheckIdentity(dir_, "robot0"); });
  EXPECT_NE(msg.find((dir_ / "robot0" / "cert.pem").string() + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not issued by " + (dir_ / "identity_ca.pem").string()), std::string::npos)
      << msg;
}

TEST_F(PkiTest, ExpiredCertificate) {
  options_.now = std::chrono::system_clock::now() - std::chrono::hours(24 * 10);
  options_.valid_days = 1;
  InitSecurityDir(dir_, options_, TestGrants());
  const std::string msg = ErrorOf([&] { CheckIdentity(dir_, "robot0"); });
  EXPECT_EQ(msg.find((dir_ / "robot0" / "cert.pem").string() + ": certificate expired on "), 0u)
      << msg;
}

TEST_F(PkiTest, NotYetValidCertificate) {
  options_.now = std::chrono::system_clock::now() + std::chrono::hours(24 * 2);
  InitSecurityDir(dir_, options_, TestGrants());
  const std::string msg = ErrorOf([&] { CheckIdentity(dir_, "robot0"); });
  EXPECT_EQ(msg.find((dir_ / "robot0" / "cert.pem").string() + ": certificate not valid before "),
            0u)
      << msg;
}

TEST_F(PkiTest, TamperedPermissions) {
  InitSecurityDir(dir_, options_, TestGrants());
  const fs::path p7s = dir_ / "robot0" / "permissions.p7s";
  std::string s = Read(p7s);
  // Flip one byte inside the signed XML (the topic name t_a becomes t_c).
  const std::size_t pos = s.find("<topic>t_a</topic>");
  ASSERT_NE(pos, std::string::npos);
  s[pos + 9] ^= 0x02;
  Write(p7s, s);
  const std::string msg = ErrorOf([&] { CheckIdentity(dir_, "robot0"); });
  EXPECT_EQ(msg.find(p7s.string() + ": signature does not verify"), 0u) << msg;
}

TEST_F(PkiTest, TamperedGovernance) {
  InitSecurityDir(dir_, options_, TestGrants());
  const fs::path p7s = dir_ / "governance.p7s";
  std::string s = Read(p7s);
  const std::size_t pos = s.find("<id>217</id>");
  ASSERT_NE(pos, std::string::npos);
  s[pos + 4] = '3';
  Write(p7s, s);
  const std::string msg = ErrorOf([&] { CheckIdentity(dir_, "robot0"); });
  EXPECT_EQ(msg.find(p7s.string() + ":"), 0u) << msg;
}

TEST_F(PkiTest, PermissionsSignedByAnotherCa) {
  InitSecurityDir(dir_, options_, TestGrants());
  const fs::path other = root_ / "other";
  InitSecurityDir(other, options_, TestGrants());
  fs::copy_file(other / "robot0" / "permissions.p7s", dir_ / "robot0" / "permissions.p7s",
                fs::copy_options::overwrite_existing);
  const std::string msg = ErrorOf([&] { CheckIdentity(dir_, "robot0"); });
  EXPECT_EQ(msg.find((dir_ / "robot0" / "permissions.p7s").string() + ":"), 0u) << msg;
}

TEST_F(PkiTest, PermissionsOfAnotherIdentity) {
  InitSecurityDir(dir_, options_, TestGrants());
  fs::copy_file(dir_ / "robot1" / "permissions.p7s", dir_ / "robot0" / "permissions.p7s",
                fs::copy_options::overwrite_existing);
  const std::string msg = ErrorOf([&] { CheckIdentity(dir_, "robot0"); });
  EXPECT_EQ(msg.find((dir_ / "robot0" / "permissions.p7s").string() + ": no grant for"), 0u) << msg;
}

TEST_F(PkiTest, MissingKeyFile) {
  InitSecurityDir(dir_, options_, TestGrants());
  fs::remove(dir_ / "robot0" / "key.pem");
  const std::string msg = ErrorOf([&] { CheckIdentity(dir_, "robot0"); });
  EXPECT_EQ(msg.find((dir_ / "robot0" / "key.pem").string() + ": cannot open"), 0u) << msg;
}

TEST_F(PkiTest, KeyDoesNotMatchCertificate) {
  InitSecurityDir(dir_, options_, TestGrants());
  fs::copy_file(dir_ / "robot1" / "key.pem", dir_ / "robot0" / "key.pem",
                fs::copy_options::overwrite_existing);
  const std::string msg = ErrorOf([&] { CheckIdentity(dir_, "robot0"); });
  EXPECT_EQ(msg.find((dir_ / "robot0" / "key.pem").string() + ": private key does not match"), 0u)
      << msg;
}

TEST_F(PkiTest, GarbageCertificate) {
  InitSecurityDir(dir_, options_, TestGrants());
  Write(dir_ / "robot0" / "cert.pem", "not a certificate\n");
  const std::string msg = ErrorOf([&] { CheckIdentity(dir_, "robot0"); });
  EXPECT_EQ(msg.find((dir_ / "robot0" / "cert.pem").string() + ": not a PEM certificate"), 0u)
      << msg;
}

TEST_F(PkiTest, UnknownIdentity) {
  InitSecurityDir(dir_, options_, TestGrants());
  const std::string msg = ErrorOf([&] { CheckIdentity(dir_, "robot9"); });
  EXPECT_EQ(msg.find((dir_ / "robot9" / "cert.pem").string() + ":"), 0u) << msg;
}

TEST_F(PkiTest, RerunReusesCas) {
  InitSecurityDir(dir_, options_, TestGrants());
  const std::string id_ca = Read(dir_ / "identity_ca.pem");
  const std::string perm_ca = Read(dir_ / "permissions_ca.pem");
  const std::string robot0_cert = Read(dir_ / "robot0" / "cert.pem");
  InitSecurityDir(dir_, options_, {{"robot2", {"t_b"}, {"t_a"}}});
  EXPECT_EQ(Read(dir_ / "identity_ca.pem"), id_ca);
  EXPECT_EQ(Read(dir_ / "permissions_ca.pem"), perm_ca);
  EXPECT_EQ(Read(dir_ / "robot0" / "cert.pem"), robot0_cert);  // untouched
  EXPECT_NO_THROW(CheckIdentity(dir_, "robot2"));
  EXPECT_NO_THROW(CheckIdentity(dir_, "robot0"));  // the re-signed governance still verifies
}

TEST_F(PkiTest, PartialCaSetIsAnError) {
  InitSecurityDir(dir_, options_, TestGrants());
  fs::remove(dir_ / "permissions_ca.key");
  const std::string msg = ErrorOf([&] { InitSecurityDir(dir_, options_, TestGrants()); });
  EXPECT_EQ(msg.find((dir_ / "permissions_ca.key").string() + ":"), 0u) << msg;
}

TEST_F(PkiTest, ParticipantPropertiesAreAbsolute) {
  InitSecurityDir(dir_, options_, TestGrants());
  // A relative dir gives absolute paths.
  const fs::path cwd = fs::current_path();
  fs::current_path(root_);
  const auto props = ParticipantProperties("sec", "robot0");
  fs::current_path(cwd);
  ASSERT_EQ(props.size(), 15u);
  std::map<std::string, std::string> m(props.begin(), props.end());
  EXPECT_EQ(m["dds.sec.auth.library.init"], "init_authentication");
  EXPECT_EQ(m["dds.sec.access.library.finalize"], "finalize_access_control");
  for (const char* k : {"dds.sec.auth.library.path", "dds.sec.crypto.library.path",
                        "dds.sec.access.library.path"}) {
    const std::string& v = m[k];
    EXPECT_TRUE(v.find("dds_security_") != std::string::npos) << k << "=" << v;
    if (v.front() == '/') {
      EXPECT_TRUE(fs::is_regular_file(v)) << v;
    }
  }
  EXPECT_EQ(m["dds.sec.auth.identity_ca"], "file:" + (dir_ / "identity_ca.pem").string());
  EXPECT_EQ(m["dds.sec.auth.identity_certificate"],
            "file:" + (dir_ / "robot0" / "cert.pem").string());
  EXPECT_EQ(m["dds.sec.auth.private_key"], "file:" + (dir_ / "robot0" / "key.pem").string());
  EXPECT_EQ(m["dds.sec.access.permissions_ca"], "file:" + (dir_ / "permissions_ca.pem").string());
  EXPECT_EQ(m["dds.sec.access.governance"], "file:" + (dir_ / "governance.p7s").string());
  EXPECT_EQ(m["dds.sec.access.permissions"],
            "file:" + (dir_ / "robot0" / "permissions.p7s").string());
}

}  // namespace
}  // namespace dcada::security
