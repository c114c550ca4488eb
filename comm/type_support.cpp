#include <twrPubSubTypes.h>

#include "comm/participant_core.hpp"

namespace twr::comm::detail {

fdds::TypeSupport make_type_support(TypeId type) {
  switch (type) {
    case TypeId::kRobotState:
      return fdds::TypeSupport(new twr::RobotStatePubSubType());
    case TypeId::kVelocityCommand:
      return fdds::TypeSupport(new twr::VelocityCommandPubSubType());
    case TypeId::kTrackerStatus:
      return fdds::TypeSupport(new twr::TrackerStatusPubSubType());
    case TypeId::kRoster:
      return fdds::TypeSupport(new twr::RosterPubSubType());
    case TypeId::kWorldStatus:
      return fdds::TypeSupport(new twr::WorldStatusPubSubType());
  }
  return fdds::TypeSupport(new twr::RobotStatePubSubType());
}

}  // namespace twr::comm::detail
