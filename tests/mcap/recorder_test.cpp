// The recorder (time-closed chunks, schemas, channels), the hand CDR decoders against
// Fast DDS's own serialization, and twr-plot's reading of a recording.
#include "recording/recorder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "comm/cdr.hpp"
#include "mcap/mcap.hpp"
#include "plot/recording.hpp"
#include "recording/cdr_view.hpp"
#include "recording/replay.hpp"

namespace {

namespace fs = std::filesystem;
using namespace twr;

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() /
          ("twr_recorder_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

twr::RobotState state(std::uint32_t id, std::uint64_t seq) {
  twr::RobotState s;
  s.id(id);
  s.seq(seq);
  s.sim_time(0.001 * static_cast<double>(seq));
  s.stamp_ns(1'000'000 + static_cast<std::int64_t>(seq));
  s.x(1.5 + static_cast<double>(seq));
  s.y(-2.25);
  s.psi(0.1);
  s.u(0.7);
  s.r(-0.3);
  return s;
}

TEST(Cdr, HandDecodersEqualFastDdsSerialization) {
  const auto bytes = comm::serialize(state(3, 42));
  ASSERT_EQ(bytes.size(), 4U + 72U);
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[1], 0x01);  // CDR little-endian
  const auto s = recording::decode_state(bytes);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->id, 3U);
  EXPECT_EQ(s->seq, 42U);
  EXPECT_EQ(s->stamp_ns, 1'000'042);
  EXPECT_EQ(s->x, 43.5);
  EXPECT_EQ(s->r, -0.3);
  twr::RobotState back;
  ASSERT_TRUE(comm::deserialize(bytes, back));
  EXPECT_EQ(back, state(3, 42));

  twr::VelocityCommand c;
  c.id(2);
  c.seq(9);
  c.state_seq(8);
  c.stamp_ns(77);
  c.u(0.5);
  c.mode(twr::BRAKE);
  c.has_error(true);
  c.x_e(0.25);
  c.psi_e(-0.125);
  const auto cv = recording::decode_command(comm::serialize(c));
  ASSERT_TRUE(cv);
  EXPECT_EQ(cv->state_seq, 8U);
  EXPECT_EQ(cv->mode, static_cast<std::uint32_t>(twr::BRAKE));
  EXPECT_TRUE(cv->has_error);
  EXPECT_EQ(cv->x_e, 0.25);
  EXPECT_EQ(cv->psi_e, -0.125);

  twr::Roster r;
  r.robots().resize(2);
  r.robots()[1].id(1);
  r.robots()[1].role(twr::FOLLOWER);
  r.robots()[1].target(0);
  r.dt(0.001);
  r.lockstep(true);
  const auto rv = recording::decode_roster(comm::serialize(r));
  ASSERT_TRUE(rv);
  ASSERT_EQ(rv->robots.size(), 2U);
  EXPECT_EQ(rv->robots[1].target, 0);
  EXPECT_EQ(rv->dt, 0.001);
  EXPECT_TRUE(rv->lockstep);
  EXPECT_FALSE(recording::decode_state(std::vector<std::uint8_t>{0, 1, 0, 0, 1}));
  EXPECT_EQ(comm::type_name(comm::TypeId::kRoster), "twr::Roster");
}

TEST(Recorder, ChunksCloseByAgeSchemasAreTheIdlAndPlotReadsIt) {
  const std::string path = temp_path("rec.mcap");
  std::int64_t now = 5'000'000;
  recording::Recorder rec(path, {.compression = mcap::Compression::kZstd, .chunk_ns = 100'000'000},
                          [&] { return now; });
  twr::Roster roster;
  roster.robots().resize(2);
  roster.robots()[0].id(0);
  roster.robots()[0].target(-1);
  roster.robots()[1].id(1);
  roster.robots()[1].role(twr::FOLLOWER);
  roster.robots()[1].target(0);
  rec.record("twr/roster", "twr::Roster", comm::serialize(roster), std::nullopt);
  for (std::uint64_t k = 0; k < 30; ++k) {
    now += 10'000'000;  // 10 ms a step: a chunk every 10 steps
    for (std::uint32_t id : {0U, 1U}) {
      const auto s = state(id, k);
      rec.record("twr/" + std::to_string(id) + "/state", "twr::RobotState", comm::serialize(s),
                 s.stamp_ns());
    }
    twr::VelocityCommand c;
    c.id(1);
    c.state_seq(k);
    c.has_error(true);
    c.x_e(0.01 * static_cast<double>(k));
    rec.record("twr/1/cmd", "twr::VelocityCommand", comm::serialize(c), c.stamp_ns());
    rec.tick();  // from the main loop: a chunk once it is 100 ms old
  }
  now += 200'000'000;
  rec.tick();                                    // closes the last chunk: it is old
  const mcap::File cut = mcap::read_file(path);  // not closed yet: as a SIGKILL leaves it
  EXPECT_FALSE(cut.complete);
  EXPECT_EQ(cut.messages.size(), 91U);
  EXPECT_GE(cut.chunks, 3U);
  rec.close();

  const mcap::File f = mcap::read_file(path);
  ASSERT_TRUE(f.complete) << f.cut;
  ASSERT_EQ(f.schemas.size(), 3U);
  for (const auto& [id, s] : f.schemas) {
    EXPECT_EQ(s.encoding, "omgidl");
    const std::string text(s.data.begin(), s.data.end());
    EXPECT_NE(text.find("module twr {"), std::string::npos);
    EXPECT_NE(text.find("struct " + s.name.substr(5) + " {"), std::string::npos) << s.name;
  }
  ASSERT_EQ(f.channels.size(), 4U);
  EXPECT_EQ(f.channels.at(2).topic, "twr/0/state");
  EXPECT_EQ(f.channels.at(2).message_encoding, "cdr");
  EXPECT_EQ(f.messages.at(1).publish_time, 1'000'000U);                 // the state's own stamp
  EXPECT_EQ(f.messages.at(0).publish_time, f.messages.at(0).log_time);  // the roster has none

  const plot::Recording p = plot::read_recording(path);
  ASSERT_EQ(p.robots.size(), 2U);
  EXPECT_EQ(p.robots[1].id, 1);
  EXPECT_EQ(p.robots[1].target, 0);
  ASSERT_EQ(p.robots[1].samples.size(), 30U);
  EXPECT_EQ(p.robots[1].samples[7].x, 8.5);
  EXPECT_EQ(p.robots[1].samples[7].x_e, 0.07);
  EXPECT_TRUE(std::isnan(p.robots[0].samples[7].x_e));  // the leader has no error
  std::remove(path.c_str());
}

TEST(Replay, TopicPatternsSelectChannelsAndAnUnmatchedOneIsNamed) {
  using recording::topic_matches;
  EXPECT_TRUE(topic_matches("twr/*/state", "twr/12/state"));
  EXPECT_FALSE(topic_matches("twr/*/state", "twr/1/cmd"));
  EXPECT_FALSE(topic_matches("twr/*", "twr/1/state"));  // '*' stays within one level
  EXPECT_TRUE(topic_matches("twr/1/*", "twr/1/status"));
  EXPECT_TRUE(topic_matches("twr/roster", "twr/roster"));
  std::map<std::uint16_t, mcap::Channel> ch{{1, {1, 1, "twr/roster", "cdr", {}}},
                                            {2, {2, 1, "twr/0/state", "cdr", {}}},
                                            {3, {3, 1, "twr/0/cmd", "cdr", {}}}};
  EXPECT_EQ(recording::select_channels(ch, {}).size(), 3U);
  EXPECT_EQ(recording::select_channels(ch, {"twr/roster", "twr/*/state"}),
            (std::set<std::uint16_t>{1, 2}));
  try {
    recording::select_channels(ch, {"twr/5/state"});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'twr/5/state' matches no topic"), std::string::npos);
  }
}

}  // namespace
