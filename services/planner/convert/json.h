#pragma once
// Protobuf messages as JSON (protobuf's own JSON mapping).

#include <google/protobuf/message.h>

#include <string>

namespace seek::convert {

// Pretty JSON, every field written (also those at their default), names as in the .proto.
std::string to_json(const google::protobuf::Message& message);

// Parses JSON into `message`. Throws InputError naming `source` with protobuf's reason.
void from_json(const std::string& text, const std::string& source,
               google::protobuf::Message* message);

}  // namespace seek::convert
