// cdr.hpp: the serialized form of the twr topic types, as Fast DDS puts it on the wire:
// the 4-byte encapsulation header (CDR little-endian: 00 01 00 00), then the CDR body.
// Made by the type's own TopicDataType::serialize (generated from idl/twr.idl), so a
// received sample serialized again gives the bytes its writer sent (padding bytes are
// zero here). For recordings (MCAP, encoding "cdr") and their replay.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "comm/types.hpp"

namespace twr::comm {

namespace detail {
std::vector<std::uint8_t> serialize_erased(TypeId type, const void* sample);
bool deserialize_erased(TypeId type, std::span<const std::uint8_t> bytes, void* sample);
}  // namespace detail

// The IDL's fully qualified name of the type: "twr::RobotState", ...
std::string type_name(TypeId type);

template <TopicType T>
std::vector<std::uint8_t> serialize(const T& sample) {
  return detail::serialize_erased(TopicTypeOf<T>::kId, &sample);
}

// False (and `out` unspecified) if `bytes` is not a serialized T.
template <TopicType T>
bool deserialize(std::span<const std::uint8_t> bytes, T& out) {
  return detail::deserialize_erased(TopicTypeOf<T>::kId, bytes, &out);
}

}  // namespace twr::comm
