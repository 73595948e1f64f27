#include "services/planner/convert/json.h"

#include <google/protobuf/util/json_util.h>

#include "services/base/error.h"

namespace seek::convert {

std::string to_json(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string out;
  const auto status = google::protobuf::util::MessageToJsonString(message, &out, options);
  SEEK_CHECK(status.ok());
  return out;
}

void from_json(const std::string& text, const std::string& source,
               google::protobuf::Message* message) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(text, message, options);
  if (!status.ok()) {
    throw InputError(source, "is not a valid " + message->GetDescriptor()->name() +
                                 " in JSON: " + std::string(status.message()));
  }
}

}  // namespace seek::convert
