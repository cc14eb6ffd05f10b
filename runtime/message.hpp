#pragma once
// Message bodies are protobuf messages moved by pointer: never copied or serialised in-process.
#include <google/protobuf/message.h>

#include <memory>
#include <string_view>
#include <type_traits>

namespace adea::runtime {

using Message = google::protobuf::Message;
using MessagePtr = std::unique_ptr<Message>;

template <class M>
concept ProtoMessage = std::is_base_of_v<Message, M>;

// Moves a message value into a heap body. Moving a protobuf message swaps its internals, so this
// costs one allocation and no field copies.
template <ProtoMessage M> MessagePtr box(M&& m) {
  return std::make_unique<std::remove_cvref_t<M>>(std::forward<M>(m));
}

inline std::string_view type_name(const Message& m) {
  return m.GetDescriptor()->full_name();
}

} // namespace adea::runtime
