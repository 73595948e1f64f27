#pragma once
// A small RAII layer over Cyclone DDS's C API (Debian ships no C++ binding). Application code
// holds these objects, never a raw dds_entity_t: each entity is deleted with its owner, samples
// taken on loan are returned, and every failing call throws DdsError naming what it was doing.
//
// One fleet = one DDS domain id + one partition (the fleet's name); topics, types and QoS are
// fixed by TopicTraits (qos.cpp), so both ends of a topic always agree.

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "seek/telemetry/telemetry.h"

namespace seek::telemetry {

class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t code);
};

// Where an agent or the aggregator meets its fleet.
struct FleetSettings {
  std::uint32_t domain = 0;
  std::string fleet = "seek";  // the DDS partition
  // Cyclone XML (inline, starting with '<') or a file path; empty: CYCLONEDDS_URI or defaults.
  std::string config;
  // A member folder of deploy/pki/seek-pki: join with DDS Security (authenticated, access
  // controlled, encrypted). Empty: a plain fleet, for one host on loopback.
  std::string credentials;
  bool secure() const { return !credentials.empty(); }
};

// Owns one entity handle; deletes it (and its children) on destruction.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity();
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const { return handle_; }

 private:
  dds_entity_t handle_ = 0;
};

// A domain participant with a publisher and a subscriber in the fleet's partition. A
// configuration that cannot be read or that Cyclone refuses is an InputError naming it.
class Participant {
 public:
  explicit Participant(const FleetSettings& settings);
  dds_entity_t get() const { return participant_.get(); }
  dds_entity_t publisher() const { return publisher_.get(); }
  dds_entity_t subscriber() const { return subscriber_.get(); }
  const FleetSettings& settings() const { return settings_; }

 private:
  FleetSettings settings_;
  // A domain made from `config` is shared by this process's participants in it, and deleted
  // (with everything in it) only when the last of them goes.
  std::shared_ptr<Entity> domain_;
  Entity participant_, publisher_, subscriber_;
};

// Name, type descriptor and QoS of each topic (specialised in qos.cpp for the generated types).
template <class T>
struct TopicTraits {
  static const char* name();
  static const dds_topic_descriptor_t& descriptor();
  static dds_qos_t* qos();  // caller deletes
};

// The topics (defined in qos.cpp).
#define SEEK_TELEMETRY_TOPIC(T)                               \
  template <>                                                 \
  const char* TopicTraits<T>::name();                         \
  template <>                                                 \
  const dds_topic_descriptor_t& TopicTraits<T>::descriptor(); \
  template <>                                                 \
  dds_qos_t* TopicTraits<T>::qos();
SEEK_TELEMETRY_TOPIC(seek_telemetry_TrialOutcome)
SEEK_TELEMETRY_TOPIC(seek_telemetry_OutcomeAck)
SEEK_TELEMETRY_TOPIC(seek_telemetry_RobotState)
SEEK_TELEMETRY_TOPIC(seek_telemetry_AgentStatus)
#undef SEEK_TELEMETRY_TOPIC

dds_entity_t create_topic(const Participant& participant, const char* name,
                          const dds_topic_descriptor_t& descriptor, dds_qos_t* qos);
dds_entity_t create_writer(const Participant& participant, dds_entity_t topic, dds_qos_t* qos,
                           const char* name);
dds_entity_t create_reader(const Participant& participant, dds_entity_t topic, dds_qos_t* qos,
                           const char* name);
void check(dds_return_t code, const std::string& what);
std::uint32_t matched_publications(dds_entity_t reader);
std::uint32_t matched_subscriptions(dds_entity_t writer);

template <class T>
class Writer {
 public:
  explicit Writer(const Participant& participant)
      : topic_(create_topic(participant, TopicTraits<T>::name(), TopicTraits<T>::descriptor(),
                            TopicTraits<T>::qos())),
        writer_(create_writer(participant, topic_.get(), TopicTraits<T>::qos(),
                              TopicTraits<T>::name())) {}
  // Reliable writers may block up to the QoS's max_blocking_time: never call from the 1 kHz loop.
  void write(const T& sample) {
    check(dds_write(writer_.get(), &sample), std::string("writing ") + TopicTraits<T>::name());
  }
  // The instance (the sample's key) will not be written again; its history may be dropped.
  void unregister(const T& sample) {
    check(dds_unregister_instance(writer_.get(), &sample),
          std::string("unregistering ") + TopicTraits<T>::name());
  }
  std::uint32_t matched() const { return matched_subscriptions(writer_.get()); }
  dds_entity_t get() const { return writer_.get(); }

 private:
  Entity topic_, writer_;
};

template <class T>
class Reader {
 public:
  explicit Reader(const Participant& participant)
      : topic_(create_topic(participant, TopicTraits<T>::name(), TopicTraits<T>::descriptor(),
                            TopicTraits<T>::qos())),
        reader_(create_reader(participant, topic_.get(), TopicTraits<T>::qos(),
                              TopicTraits<T>::name())) {}

  // Takes up to `max` samples and calls `visit` for each one that carries data (disposals and
  // unregistrations carry none). Returns the number visited.
  int take(const std::function<void(const T&)>& visit, int max = 64) {
    constexpr int kBatch = 64;
    void* samples[kBatch];
    dds_sample_info_t infos[kBatch];
    int visited = 0;
    while (max > 0) {
      samples[0] = nullptr;  // loan
      const int want = max < kBatch ? max : kBatch;
      const dds_return_t n = dds_take(reader_.get(), samples, infos, static_cast<size_t>(want),
                                      static_cast<uint32_t>(want));
      check(n, std::string("taking ") + TopicTraits<T>::name());
      for (int i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          visit(*static_cast<const T*>(samples[i]));
          ++visited;
        }
      }
      if (n > 0) dds_return_loan(reader_.get(), samples, n);
      if (n < want) break;
      max -= n;
    }
    return visited;
  }
  std::uint32_t matched() const { return matched_publications(reader_.get()); }
  dds_entity_t get() const { return reader_.get(); }

 private:
  Entity topic_, reader_;
};

// Blocks a thread until a reader has data, a wake() or a timeout.
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  template <class T>
  void attach(const Reader<T>& reader) {
    attach_reader(reader.get());
  }
  // Returns false on timeout.
  bool wait(std::chrono::nanoseconds timeout);
  void wake();  // thread-safe

 private:
  void attach_reader(dds_entity_t reader);
  Entity waitset_, guard_;
  std::vector<Entity> conditions_;
};

// Strings in generated samples are char*: these bridge them to std::string. A written sample
// only reads its strings, so pointing at a std::string's buffer is safe while it lives.
inline char* sample_string(const std::string& s) { return const_cast<char*>(s.c_str()); }
inline char* sample_string(const char* s) { return const_cast<char*>(s); }
inline std::string text_of(const char* s) { return s ? s : ""; }

// Reads a config given as a file path into XML; inline XML is returned as is.
std::string config_xml(const std::string& config);

}  // namespace seek::telemetry
