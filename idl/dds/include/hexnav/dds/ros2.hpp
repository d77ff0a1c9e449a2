#pragma once

// ROS 2 names (docs/dds.md#ros-2-names): the services' `--ros2-names` also publish their status
// and state under ROS 2's conventions, so ROS 2 nodes (rmw_fastrtps, rmw_cyclonedds) subscribe to
// them with the interfaces of ros2/hexnav_msgs: topic rt/hexnav/<name>, keyless type
// hexnav_msgs::msg::dds_::<Type>_ (ROS 2 endpoints have no keys, and a keyless endpoint never
// matches a keyed one). The keyless types are made at build time from idl/ (ros2_types.cmake),
// which also checks at compile time that each has its hexnav type's C layout: a Ros2Writer writes
// the service's own hexnav sample, with no copy and no allocation beyond the hexnav write's.

#include <optional>

#include "hexnav/dds/endpoint.hpp"
#include "ros2_executive_status.h"
#include "ros2_planner_status.h"
#include "ros2_vehicle_state.h"

namespace hexnav::dds {

template <class T>
struct Ros2Traits;

#define HEXNAV_DDS_ROS2(Type, Ros2Type, topic_name)                                 \
  template <>                                                                       \
  struct Ros2Traits<Type> {                                                         \
    static const dds_topic_descriptor_t* descriptor() { return &Ros2Type##_desc; }  \
    static constexpr const char* name = topic_name;                                 \
    static_assert(sizeof(Type) == sizeof(Ros2Type), "layout: ros2_layout_check.cpp"); \
  }

HEXNAV_DDS_ROS2(hexnav_msg_VehicleState, hexnav_msgs_msg_dds__VehicleState_, "rt/hexnav/vehicle_state");
HEXNAV_DDS_ROS2(hexnav_msg_ExecutiveStatus, hexnav_msgs_msg_dds__ExecutiveStatus_, "rt/hexnav/executive_status");
HEXNAV_DDS_ROS2(hexnav_msg_PlannerStatus, hexnav_msgs_msg_dds__PlannerStatus_, "rt/hexnav/planner_status");

#undef HEXNAV_DDS_ROS2

// A keyless topic and writer under ROS 2's name for hexnav type T, on `qos` (the hexnav topic's
// profile: ROS 2's default reader, reliable volatile keep-last 10, matches every one of them).
template <class T>
class Ros2Writer {
 public:
  Ros2Writer(const Participant& p, const Qos& qos)
      : topic_(check(dds_create_topic(p.handle(), Ros2Traits<T>::descriptor(), Ros2Traits<T>::name, qos.get(), nullptr),
                     Ros2Traits<T>::name)),
        writer_(check(dds_create_writer(p.handle(), topic_.handle(), qos.get(), nullptr), Ros2Traits<T>::name)) {}
  // The hexnav sample itself: the keyless type has its layout (checked when idl/ builds).
  dds_return_t write(const T& s) noexcept { return dds_write(writer_.handle(), &s); }
  dds_entity_t handle() const noexcept { return writer_.handle(); }
  int matched() const noexcept { return matched_subscriptions(writer_.handle()); }

 private:
  Entity topic_;
  Entity writer_;
};

// The optional mirror a service keeps: writes when enabled, nothing otherwise.
template <class T>
class Ros2Mirror {
 public:
  void enable(const Participant& p, const Qos& qos) { w_.emplace(p, qos); }
  bool enabled() const noexcept { return w_.has_value(); }
  dds_return_t write(const T& s) noexcept { return w_ ? w_->write(s) : DDS_RETCODE_OK; }
  const Ros2Writer<T>* writer() const noexcept { return w_ ? &*w_ : nullptr; }

 private:
  std::optional<Ros2Writer<T>> w_;
};

}  // namespace hexnav::dds
