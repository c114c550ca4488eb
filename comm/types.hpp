// types.hpp: the twr IDL types that Writer<T>/Reader<T> accept (generated twr.h).
#pragma once

#include <twr.h>

namespace twr::comm {

enum class TypeId {
  kRobotState,
  kVelocityCommand,
  kTrackerStatus,
  kRoster,
  kWorldStatus,
  kStateBatch
};

template <class T>
struct TopicTypeOf;  // defined only for the topic types below
template <>
struct TopicTypeOf<twr::RobotState> {
  static constexpr TypeId kId = TypeId::kRobotState;
};
template <>
struct TopicTypeOf<twr::VelocityCommand> {
  static constexpr TypeId kId = TypeId::kVelocityCommand;
};
template <>
struct TopicTypeOf<twr::TrackerStatus> {
  static constexpr TypeId kId = TypeId::kTrackerStatus;
};
template <>
struct TopicTypeOf<twr::Roster> {
  static constexpr TypeId kId = TypeId::kRoster;
};

template <>
struct TopicTypeOf<twr::WorldStatus> {
  static constexpr TypeId kId = TypeId::kWorldStatus;
};

template <>
struct TopicTypeOf<twr::StateBatch> {
  static constexpr TypeId kId = TypeId::kStateBatch;
};

template <class T>
concept TopicType = requires {
  TopicTypeOf<T>::kId;
};

}  // namespace twr::comm
