// Topic names, clocks, domain-id validation and profile-file location: no traffic.
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

#include "comm/clock.hpp"
#include "comm/participant.hpp"
#include "comm/profiles.hpp"
#include "comm/topics.hpp"

namespace twr::comm {
namespace {

// Sets an environment variable for one scope and restores the previous value.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_) {
      setenv(name_, old_->c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(TopicNames, FollowTheDesignTable) {
  EXPECT_EQ(state_topic(3), "twr/3/state");
  EXPECT_EQ(cmd_topic(0), "twr/0/cmd");
  EXPECT_EQ(status_topic(12), "twr/12/status");
  EXPECT_EQ(roster_topic(), "twr/roster");
}

TEST(MonotonicClock, NeverGoesBackwards) {
  const auto a = monotonic_ns();
  const auto b = monotonic_ns();
  EXPECT_GT(a, 0);
  EXPECT_GE(b, a);
}

TEST(Participant, RejectsDomainIdOutOfRangeNamingTheValue) {
  for (int bad : {-1, 233, 1000}) {
    try {
      Participant p(bad, "twr-test-bad-domain");
      FAIL() << "domain id " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::to_string(bad)), std::string::npos) << e.what();
    }
  }
}

TEST(Profiles, EnvVarWinsAndMissingFileIsNamed) {
  const std::string missing = "/nonexistent/twr/qos_profiles.xml";
  ScopedEnv env(kProfilesEnvVar, missing.c_str());
  EXPECT_EQ(profiles_path().string(), missing);
  try {
    Participant p(TWR_TEST_DOMAIN_MISC, "twr-test-missing-profiles");
    FAIL() << "participant created without a profiles file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

TEST(Profiles, CompiledInPathExistsAndLoads) {
  ScopedEnv env(kProfilesEnvVar, "");
  EXPECT_NO_THROW(load_profiles(profiles_path())) << profiles_path();
}

}  // namespace
}  // namespace twr::comm
