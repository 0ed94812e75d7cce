#pragma once
// The C types idlc generates from schemas/*.idl, each with its topic descriptor and the
// topic name hitch uses for it. A DDS topic is (name, type); partitions and domain ids keep
// systems apart (docs/security.md).
#include <dds/dds.h>

#include "control_command.h"
#include "distributed.h"
#include "event.h"
#include "health_report.h"
#include "operator_command.h"
#include "plan.h"
#include "supervisor_status.h"
#include "vehicle_state.h"

namespace hitch::dds {

template <typename T>
struct TopicType;

#define HITCH_DDS_TOPIC(type, topic_name)                                                  \
  template <>                                                                              \
  struct TopicType<hitch_msg_##type> {                                                     \
    static const dds_topic_descriptor_t& descriptor() noexcept { return hitch_msg_##type##_desc; } \
    static constexpr const char* kName = topic_name;                                      \
  };

HITCH_DDS_TOPIC(VehicleState, "hitch_vehicle_state")
HITCH_DDS_TOPIC(ControlCommand, "hitch_control_command")
HITCH_DDS_TOPIC(Plan, "hitch_plan")
HITCH_DDS_TOPIC(SupervisorStatus, "hitch_supervisor_status")
HITCH_DDS_TOPIC(HealthReport, "hitch_health_report")
HITCH_DDS_TOPIC(Event, "hitch_event")
HITCH_DDS_TOPIC(OperatorCommand, "hitch_operator_command")
HITCH_DDS_TOPIC(TrailerRequest, "hitch_distributed_request")
HITCH_DDS_TOPIC(TrailerPlan, "hitch_distributed_trailer_plan")

#undef HITCH_DDS_TOPIC

// The standby supervisor's SupervisorStatus has a topic of its own, so that DDS access control
// (per topic, not per key) lets only the standby's identity write it and only the graph's write
// the graph's (hitch_supervisor_status, TopicType<hitch_msg_SupervisorStatus>::kName).
inline constexpr const char* kStandbyStatusTopic = "hitch_standby_status";

// Copies text into a bounded IDL string (char[N]), cutting it to N-1 characters.
template <std::size_t N>
void copy_bounded(char (&out)[N], const char* text) noexcept {
  std::size_t i = 0;
  for (; text != nullptr && text[i] != '\0' && i + 1 < N; ++i) out[i] = text[i];
  for (; i < N; ++i) out[i] = '\0';
}

}  // namespace hitch::dds
