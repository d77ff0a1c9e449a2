#pragma once

// The IDL text of every hexnav topic's type, as a recording or a Foxglove client needs it to
// decode the raw CDR (docs/recording.md): the type's file and every file it includes, in
// dependency order, without the #include lines; schema name "hexnav::msg::<Type>", encoding
// `omgidl`. Generated from idl/*.idl at build time (idl/cmake/idl_schemas.cmake). No DDS here.
#include <span>
#include <string_view>

namespace hexnav::msgs {

struct IdlSchema {
  std::string_view topic;      // "hexnav/vehicle_state"
  std::string_view type_name;  // "hexnav::msg::VehicleState"
  std::string_view idl;        // self-contained IDL text
};

// Every topic of docs/dds.md#topics, in that table's order.
std::span<const IdlSchema> idl_schemas();
// The topic's schema, nullptr for a name that is not a hexnav topic.
const IdlSchema* idl_schema(std::string_view topic);

}  // namespace hexnav::msgs
