#include <twrPubSubTypes.h>

#include "comm/participant_core.hpp"

namespace twr::comm::detail {

namespace {

// fastddsgen 2.3 declares every struct with an enum or boolean member unbounded
// (is_bounded() false), VelocityCommand included, although its largest CDR form is
// fixed (getMaxCdrSerializedSize: every member has a fixed size). Fast DDS's
// data-sharing (AUTO) needs a bounded type, so without this cmd went over the SHM
// transport while state went by data-sharing. It is not plain (padding, a bool), so
// samples are still serialized into the shared pool; no loans.
class BoundedVelocityCommandPubSubType : public twr::VelocityCommandPubSubType {
 public:
  bool is_bounded() const override { return true; }
};

}  // namespace

fdds::TypeSupport make_type_support(TypeId type) {
  switch (type) {
    case TypeId::kRobotState:
      return fdds::TypeSupport(new twr::RobotStatePubSubType());
    case TypeId::kVelocityCommand:
      return fdds::TypeSupport(new BoundedVelocityCommandPubSubType());
    case TypeId::kTrackerStatus:
      return fdds::TypeSupport(new twr::TrackerStatusPubSubType());
    case TypeId::kRoster:
      return fdds::TypeSupport(new twr::RosterPubSubType());
    case TypeId::kWorldStatus:
      return fdds::TypeSupport(new twr::WorldStatusPubSubType());
    case TypeId::kStateBatch:
      return fdds::TypeSupport(new twr::StateBatchPubSubType());
  }
  return fdds::TypeSupport(new twr::RobotStatePubSubType());
}

}  // namespace twr::comm::detail
