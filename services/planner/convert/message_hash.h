#pragma once
// Content hashes of protobuf messages: the ids of skills and plans.

#include <google/protobuf/message.h>

#include <string>

namespace seek::convert {

// SHA-256 (16 hex digits) of the message's deterministic binary encoding. Messages without
// map fields have one canonical encoding, so equal content gives equal ids on every machine.
std::string message_content_hash(const google::protobuf::Message& message);

}  // namespace seek::convert
