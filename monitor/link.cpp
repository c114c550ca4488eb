#include "monitor/link.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

#include "comm/cdr.hpp"
#include "comm/clock.hpp"
#include "comm/topics.hpp"
#include "guard/message_check.hpp"
#include "guard/state_batch.hpp"

namespace twr::monitor {

namespace {
// The sample's serialized bytes into the recording (as received: before any check).
template <class T>
void record(recording::Recorder* rec, const std::string& topic, const T& sample) {
  if (rec == nullptr) return;
  static const std::string type = comm::type_name(comm::TopicTypeOf<T>::kId);
  std::optional<std::int64_t> publish;
  if constexpr (requires { sample.stamp_ns(); }) publish = sample.stamp_ns();
  rec->record(topic, type, comm::serialize(sample), publish);
}
}  // namespace

SampleLog::SampleLog(const std::string& path) : path_(path) {
  file_.reset(std::fopen(path.c_str(), "w"));
  if (!file_) throw std::runtime_error("--csv: cannot open '" + path + "' for writing");
  std::fprintf(file_.get(), "%s\n", kHeader);
}

void SampleLog::flush_if_due_locked(std::int64_t recv_ns) {
  if (flushed_ns_ && recv_ns - *flushed_ns_ < kFlushNs) return;
  std::fflush(file_.get());
  flushed_ns_ = recv_ns;
}

void SampleLog::state(const twr::RobotState& s, std::int64_t recv_ns) {
  std::lock_guard lock(mutex_);
  if (!file_) return;  // closed
  std::fprintf(file_.get(), "state,%u,%llu,,%.17g,%lld,,%lld,%.17g,%.17g,%.17g,%.17g,%.17g,,,\n",
               s.id(), static_cast<unsigned long long>(s.seq()), s.sim_time(),
               static_cast<long long>(s.stamp_ns()), static_cast<long long>(recv_ns), s.x(), s.y(),
               s.psi(), s.u(), s.r());
  flush_if_due_locked(recv_ns);
}

void SampleLog::command(const twr::VelocityCommand& c, std::int64_t recv_ns) {
  std::lock_guard lock(mutex_);
  if (!file_) return;  // closed
  std::fprintf(file_.get(), "cmd,%u,%llu,%llu,,%lld,%lld,%lld,,,,%.17g,%.17g,", c.id(),
               static_cast<unsigned long long>(c.seq()),
               static_cast<unsigned long long>(c.state_seq()), static_cast<long long>(c.stamp_ns()),
               static_cast<long long>(c.state_stamp_ns()), static_cast<long long>(recv_ns), c.u(),
               c.r());
  if (c.has_error()) {
    std::fprintf(file_.get(), "%.17g,%.17g,%.17g\n", c.x_e(), c.y_e(), c.psi_e());
  } else {
    std::fputs(",,\n", file_.get());
  }
  flush_if_due_locked(recv_ns);
}

void SampleLog::close() {
  std::lock_guard lock(mutex_);
  if (!file_) return;
  const bool bad = std::ferror(file_.get()) != 0;
  if (std::fclose(file_.release()) != 0 || bad) {
    throw std::runtime_error("--csv: writing '" + path_ + "' failed");
  }
}

Link::Link(int domain, const comm::Transport& transport, Model& model, SampleLog* log,
           recording::Recorder* recorder, bool state_batch)
    : model_(model),
      log_(log),
      recorder_(recorder),
      participant_(domain, "twr-monitor", transport),
      state_batch_(state_batch) {
  roster_ = std::make_unique<comm::Reader<twr::Roster>>(participant_, comm::roster_topic(),
                                                        comm::kRosterProfile, comm::ReaderOptions{},
                                                        [this](const twr::Roster& r,
                                                               const comm::SampleOrigin& from) {
                                                          record(recorder_, comm::roster_topic(), r);
                                                          on_roster(r, from.participant);
                                                        });
  world_ = std::make_unique<comm::Reader<twr::WorldStatus>>(
      participant_, comm::world_status_topic(), comm::kStatusProfile, comm::ReaderOptions{},
      [this](const twr::WorldStatus& w, const comm::SampleOrigin& from) {
        record(recorder_, comm::world_status_topic(), w);
        {
          std::lock_guard lock(source_mutex_);
          if (source_.world() != from.participant) return;  // not the world's
        }
        twr::WorldStatus shown = w;  // its text is printed
        guard::make_printable(shown);
        model_.on_world(shown);
      });
  if (state_batch_) {
    batch_ = std::make_unique<comm::Reader<twr::StateBatch>>(
        participant_, comm::state_batch_topic(), comm::kStateProfile, comm::ReaderOptions{},
        [this](const twr::StateBatch& b, const comm::SampleOrigin& from) { on_batch(b, from); });
  }
}

void Link::apply_roster(const twr::Roster& r) {
  epoch_.store(r.epoch());
  twr::Roster shown = r;  // its text is printed
  guard::make_printable(shown);
  model_.on_roster(shown);
}

void Link::on_roster(const twr::Roster& r, std::uint64_t participant) {
  {
    std::lock_guard lock(source_mutex_);
    if (source_.on_roster(participant, comm::monotonic_ns()) ==
        protocol::WorldSource::Verdict::kForeign) {
      kept_roster_ = r;  // a restarted world's, or a forger's: believed only once the world is silent
      return;
    }
    kept_roster_.reset();
  }
  apply_roster(r);
}

bool Link::believed(std::uint64_t participant, std::uint32_t id, std::int64_t now_ns) {
  protocol::WorldSource::Verdict v;
  {
    std::lock_guard lock(source_mutex_);
    v = source_.on_state(participant, now_ns);
  }
  if (v == protocol::WorldSource::Verdict::kForeign) {
    model_.on_dropped(id, "state", twr::DROP_FOREIGN_WRITER, now_ns);
  }
  return v == protocol::WorldSource::Verdict::kWorld;
}

void Link::on_batch(const twr::StateBatch& b, const comm::SampleOrigin& from) {
  record(recorder_, comm::state_batch_topic(), b);
  const std::int64_t t = comm::monotonic_ns();
  model_.roster_ids(batch_roster_);
  const std::vector<std::uint32_t>& roster = batch_roster_;
  {
    protocol::WorldSource::Verdict v;
    {
      std::lock_guard lock(source_mutex_);
      v = source_.on_state(from.participant, t);
    }
    if (v == protocol::WorldSource::Verdict::kUnknown) return;
    if (v == protocol::WorldSource::Verdict::kForeign) {
      // Dropped whole: counted on each robot of the roster that it carries an entry for.
      for (const twr::RobotState& s : b.states()) {
        if (std::find(roster.begin(), roster.end(), s.id()) != roster.end()) {
          model_.on_dropped(s.id(), "state", twr::DROP_FOREIGN_WRITER, t);
        }
      }
      return;
    }
  }
  for (const twr::RobotState& s : b.states()) {
    const std::uint32_t id = s.id();
    // Before the first roster every entry is looked at; after it, only the roster's robots.
    if (!roster.empty() && std::find(roster.begin(), roster.end(), id) == roster.end()) {
      model_.on_dropped(id, "state", twr::DROP_WRONG_ID, t);
      continue;
    }
    if (const auto fault = guard::entry_fault(b, s)) {
      model_.on_dropped(id, "state", *fault, t);
      continue;
    }
    auto it = batch_guards_.find(id);
    if (it == batch_guards_.end()) {
      guard::StateLimits limits;
      limits.check_stamps = participant_.transport().kind != comm::TransportKind::kUdpInterface;
      it = batch_guards_.emplace(id, RunGuard<guard::StateGuard>{guard::StateGuard(id, limits)})
               .first;
    }
    const guard::Verdict v = it->second.check(s, epoch_.load(), t);
    if (v.kind == guard::Verdict::kDrop) {
      model_.on_dropped(id, "state", v.reason, t);
      continue;
    }
    model_.on_state(s, t);
    if (log_) log_->state(s, t);
  }
}

Link::~Link() { stop(); }

void Link::stop() {
  // Callbacks stop before the model and log they use can go away.
  batch_.reset();
  robots_.clear();
  world_.reset();
  roster_.reset();
}

void Link::sync() {
  std::optional<twr::Roster> takeover;  // the world went silent: a restarted world's roster
  {
    std::lock_guard lock(source_mutex_);
    if (source_.tick(comm::monotonic_ns()) && kept_roster_) std::swap(takeover, kept_roster_);
  }
  if (takeover) apply_roster(*takeover);
  const std::vector<std::uint32_t> ids = model_.roster_ids();
  // Reclaimed: the readers of ids the newest roster no longer names (a robot the world
  // removed, an old world's), so no roster leaves readers behind for good.
  for (auto it = robots_.begin(); it != robots_.end();) {
    it = std::find(ids.begin(), ids.end(), it->first) == ids.end() ? robots_.erase(it) : std::next(it);
  }
  for (std::uint32_t id : ids) {
    if (robots_.count(id) != 0) continue;
    RobotEndpoints& r = robots_[id];
    // Each guard is used by its reader's listener only; created before the reader.
    guard::StateLimits state_limits;
    guard::CommandLimits command_limits;
    state_limits.check_stamps = command_limits.check_stamps =
        participant_.transport().kind != comm::TransportKind::kUdpInterface;
    r.state_guard = std::make_unique<RunGuard<guard::StateGuard>>(
        RunGuard<guard::StateGuard>{guard::StateGuard(id, state_limits)});
    r.command_guard = std::make_unique<RunGuard<guard::CommandGuard>>(
        RunGuard<guard::CommandGuard>{guard::CommandGuard(id, command_limits)});
    if (!state_batch_)
      r.state = std::make_unique<comm::Reader<twr::RobotState>>(
          participant_, comm::state_topic(id), comm::kStateProfile, comm::ReaderOptions{},
          [this, id, g = r.state_guard.get(),
           topic = comm::state_topic(id)](const twr::RobotState& s, const comm::SampleOrigin& from) {
            record(recorder_, topic, s);
            const std::int64_t t = comm::monotonic_ns();
            if (!believed(from.participant, id, t)) return;
            const guard::Verdict v = g->check(s, epoch_.load(), t);
            if (v.kind == guard::Verdict::kDrop) return model_.on_dropped(id, "state", v.reason, t);
            model_.on_state(s, t);
            if (log_) log_->state(s, t);
          });
    r.command = std::make_unique<comm::Reader<twr::VelocityCommand>>(
        participant_, comm::cmd_topic(id), comm::kCmdProfile, comm::ReaderOptions{},
        [this, id, g = r.command_guard.get(), topic = comm::cmd_topic(id)](const twr::VelocityCommand& c) {
          record(recorder_, topic, c);
          const std::int64_t t = comm::monotonic_ns();
          const guard::Verdict v = g->check(c, epoch_.load(), t);
          if (v.kind == guard::Verdict::kDrop) return model_.on_dropped(id, "command", v.reason, t);
          model_.on_command(c, t);
          if (log_) log_->command(c, t);
        });
    r.status = std::make_unique<comm::Reader<twr::TrackerStatus>>(
        participant_, comm::status_topic(id), comm::kStatusProfile, comm::ReaderOptions{},
        [this, id, topic = comm::status_topic(id)](const twr::TrackerStatus& s) {
          record(recorder_, topic, s);
          if (!guard::status_fault(s, id).empty()) {
            return model_.on_dropped(id, "status", s.id() != id ? twr::DROP_WRONG_ID : twr::DROP_OUT_OF_LIMITS,
                                     comm::monotonic_ns());
          }
          twr::TrackerStatus shown = s;  // its text is printed
          guard::make_printable(shown);
          model_.on_status(id, shown);
        });
  }
}

}  // namespace twr::monitor
