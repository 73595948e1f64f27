// Signed skills against a real PKI made with deploy/pki/seek-pki: each way a skill can fail to
// be one the fleet issued gives its own verdict and a reason a person can act on.

#include "services/telemetry/skill_signature.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "services/base/error.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/skill_convert.h"
#include "services/telemetry/fleet_credentials.h"
#include "tests/support/fleet_pki.h"
#include "tests/support/process.h"

namespace seek::telemetry {
namespace {

class SkillSignature : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing::scratch_directory("SkillSignature." + std::to_string(getpid()));
    testing::seek_pki("init", dir_ + "/pki", {"--fleet", "skills"});
    testing::seek_pki("aggregator", dir_ + "/pki", {"registry"});
    testing::seek_pki("aggregator", dir_ + "/pki", {"old-registry"});
    testing::seek_pki("robot", dir_ + "/pki", {"robot-1"});
    testing::seek_pki("revoke", dir_ + "/pki", {"old-registry"});
    testing::seek_pki("init", dir_ + "/elsewhere", {"--fleet", "skills"});
    testing::seek_pki("aggregator", dir_ + "/elsewhere", {"registry"});
  }
  static IdentitySigner signer(const std::string& pki, const std::string& member) {
    return IdentitySigner(FleetCredentials(dir_ + "/" + pki + "/members/" + member));
  }
  // What robot-1 trusts: its folder's identity CA and CRL.
  static SkillVerifier robot_verifier() {
    const std::string robot = dir_ + "/pki/members/robot-1";
    return SkillVerifier(robot + "/identity_ca.pem", robot + "/crl.pem");
  }
  static v1::Skill example() {
    v1::Skill skill;
    convert::from_json(testing::read_file(std::string(SEEK_SOURCE_DIR) +
                                          "/tests/fixtures/skills/example_skill.json"),
                       "example_skill.json", &skill);
    return skill;
  }
  static v1::Skill signed_by(const std::string& pki, const std::string& member) {
    v1::Skill skill = example();
    sign_skill(&skill, "peg", 3, 1.8e9, signer(pki, member));
    return skill;
  }
  static inline std::string dir_;
};

TEST_F(SkillSignature, AVersionTheRegistrySignedVerifiesAndKeepsItsContentId) {
  const v1::Skill skill = signed_by("pki", "registry");
  EXPECT_EQ(skill.signature().family(), "peg");
  EXPECT_EQ(skill.signature().version(), 3u);
  EXPECT_EQ(convert::skill_content_id(skill), example().id());  // the signature is not content
  const SkillCheck check = robot_verifier().verify(skill);
  EXPECT_EQ(check.verdict, Verdict::kValid) << check.reason();
  EXPECT_EQ(check.signer, "registry");
  EXPECT_EQ(check.reason(), "");
  // A skill file is JSON: the signature survives being written and read again.
  v1::Skill reread;
  convert::from_json(convert::to_json(skill), "skill.json", &reread);
  EXPECT_EQ(robot_verifier().verify(reread).verdict, Verdict::kValid);
}

TEST_F(SkillSignature, AnUnsignedSkillIsRefusedAsUnsigned) {
  const SkillCheck check = robot_verifier().verify(example());
  EXPECT_EQ(check.verdict, Verdict::kUnsigned);
  EXPECT_EQ(check.reason().rfind("unsigned: ", 0), 0u) << check.reason();
  v1::Skill no_value = signed_by("pki", "registry");
  no_value.mutable_signature()->clear_value();
  EXPECT_EQ(robot_verifier().verify(no_value).verdict, Verdict::kUnsigned);
}

TEST_F(SkillSignature, AnyChangeAfterSigningIsTampering) {
  v1::Skill harder = signed_by("pki", "registry");
  harder.mutable_press()->set_seat(harder.press().seat() + 50);  // a harder press
  harder.clear_id();                                             // and its content id again
  harder.set_id(convert::skill_content_id(harder));
  SkillCheck check = robot_verifier().verify(harder);
  EXPECT_EQ(check.verdict, Verdict::kBadSignature);
  EXPECT_EQ(check.reason().rfind("tampered: ", 0), 0u) << check.reason();

  v1::Skill renumbered = signed_by("pki", "registry");
  renumbered.mutable_signature()->set_version(9);  // passed off as a newer version
  EXPECT_EQ(robot_verifier().verify(renumbered).verdict, Verdict::kBadSignature);
  v1::Skill moved = signed_by("pki", "registry");
  moved.mutable_signature()->set_family("socket");  // or as another family's
  EXPECT_EQ(robot_verifier().verify(moved).verdict, Verdict::kBadSignature);
}

TEST_F(SkillSignature, ARobotsKeyCannotIssueASkill) {
  const SkillCheck check = robot_verifier().verify(signed_by("pki", "robot-1"));
  EXPECT_EQ(check.verdict, Verdict::kNotASigner);
  EXPECT_EQ(check.signer, "robot-1");
  EXPECT_EQ(
      check.reason().rfind("unknown signer: robot-1's certificate does not allow code signing", 0),
      0u)
      << check.reason();
}

TEST_F(SkillSignature, AnotherFleetsRegistryIsAnUnknownSigner) {
  const SkillCheck check = robot_verifier().verify(signed_by("elsewhere", "registry"));
  EXPECT_EQ(check.verdict, Verdict::kUntrusted);
  EXPECT_EQ(check.reason().rfind("unknown signer: ", 0), 0u) << check.reason();
}

TEST_F(SkillSignature, ARevokedRegistrysSignatureIsRefused) {
  const SkillCheck check = robot_verifier().verify(signed_by("pki", "old-registry"));
  EXPECT_EQ(check.verdict, Verdict::kRevoked);
  EXPECT_EQ(check.reason().rfind("revoked signer: old-registry", 0), 0u) << check.reason();
}

TEST_F(SkillSignature, AMissingTrustAnchorIsAnInputErrorNamingTheFile) {
  try {
    SkillVerifier(dir_ + "/nowhere/identity_ca.pem", dir_ + "/pki/fleet/crl.pem");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere/identity_ca.pem"), std::string::npos);
  }
}

}  // namespace
}  // namespace seek::telemetry
