// The one place topic names and QoS are set: both ends of each topic are made from these.
#include "services/telemetry/dds.h"

namespace seek::telemetry {
namespace {

dds_qos_t* reliable() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  return q;
}

}  // namespace

// Outcomes: kept by the writer for late-joining aggregators until acknowledged.
template <>
const char* TopicTraits<seek_telemetry_TrialOutcome>::name() {
  return "seek_TrialOutcome";
}
template <>
const dds_topic_descriptor_t& TopicTraits<seek_telemetry_TrialOutcome>::descriptor() {
  return seek_telemetry_TrialOutcome_desc;
}
template <>
dds_qos_t* TopicTraits<seek_telemetry_TrialOutcome>::qos() {
  dds_qos_t* q = reliable();
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  return q;
}

template <>
const char* TopicTraits<seek_telemetry_OutcomeAck>::name() {
  return "seek_OutcomeAck";
}
template <>
const dds_topic_descriptor_t& TopicTraits<seek_telemetry_OutcomeAck>::descriptor() {
  return seek_telemetry_OutcomeAck_desc;
}
template <>
dds_qos_t* TopicTraits<seek_telemetry_OutcomeAck>::qos() {
  dds_qos_t* q = reliable();
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  return q;
}

// State: the newest sample per robot is all anyone wants; a lost one is replaced 10 ms later.
template <>
const char* TopicTraits<seek_telemetry_RobotState>::name() {
  return "seek_RobotState";
}
template <>
const dds_topic_descriptor_t& TopicTraits<seek_telemetry_RobotState>::descriptor() {
  return seek_telemetry_RobotState_desc;
}
template <>
dds_qos_t* TopicTraits<seek_telemetry_RobotState>::qos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  return q;
}

// Status: the latest per robot, also for late joiners; a writer silent for 3 s is not alive.
template <>
const char* TopicTraits<seek_telemetry_AgentStatus>::name() {
  return "seek_AgentStatus";
}
template <>
const dds_topic_descriptor_t& TopicTraits<seek_telemetry_AgentStatus>::descriptor() {
  return seek_telemetry_AgentStatus_desc;
}
template <>
dds_qos_t* TopicTraits<seek_telemetry_AgentStatus>::qos() {
  dds_qos_t* q = reliable();
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(3));
  return q;
}

}  // namespace seek::telemetry
