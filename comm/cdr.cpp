#include "comm/cdr.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <array>
#include <cstring>
#include <limits>

#include "comm/participant_core.hpp"

namespace twr::comm {

namespace {
using eprosima::fastrtps::rtps::SerializedPayload_t;
namespace fdds = eprosima::fastdds::dds;

// One type support per type, made on first use (serialize/deserialize are const and
// keep no state, so threads may share them).
fdds::TypeSupport& support(TypeId type) {
  static std::array<fdds::TypeSupport, 6> all = {
      detail::make_type_support(TypeId::kRobotState),
      detail::make_type_support(TypeId::kVelocityCommand),
      detail::make_type_support(TypeId::kTrackerStatus),
      detail::make_type_support(TypeId::kRoster),
      detail::make_type_support(TypeId::kWorldStatus),
      detail::make_type_support(TypeId::kStateBatch)};
  return all.at(static_cast<std::size_t>(type));
}
}  // namespace

std::string type_name(TypeId type) { return support(type)->getName(); }

namespace detail {

std::vector<std::uint8_t> serialize_erased(TypeId type, const void* sample) {
  fdds::TypeSupport& ts = support(type);
  void* data = const_cast<void*>(sample);  // serialize() takes void*; it only reads
  const std::uint32_t size = ts->getSerializedSizeProvider(data)();
  thread_local SerializedPayload_t payload;
  if (payload.max_size < size) payload.reserve(size);
  std::memset(payload.data, 0, payload.max_size);
  payload.length = 0;
  if (!ts->serialize(data, &payload)) return {};
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

bool deserialize_erased(TypeId type, std::span<const std::uint8_t> bytes, void* sample) {
  fdds::TypeSupport& ts = support(type);
  // A payload's sizes are 32-bit: more bytes are no sample (and would not fit).
  if (bytes.size() > std::numeric_limits<std::uint32_t>::max()) return false;
  thread_local SerializedPayload_t payload;
  if (payload.max_size < bytes.size()) payload.reserve(static_cast<std::uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  payload.pos = 0;
  try {
    return ts->deserialize(&payload, sample);
  } catch (...) {  // fastcdr throws NotEnoughMemoryException on a short buffer
    return false;
  }
}

}  // namespace detail
}  // namespace twr::comm
