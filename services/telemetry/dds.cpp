#include "services/telemetry/dds.h"

#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "services/base/error.h"
#include "services/telemetry/fleet_credentials.h"

namespace seek::telemetry {

DdsError::DdsError(const std::string& what, dds_return_t code)
    : std::runtime_error("DDS: " + what + " failed: " + dds_strretcode(code)) {}

void check(dds_return_t code, const std::string& what) {
  if (code < 0) throw DdsError(what, code);
}

Entity::~Entity() {
  if (handle_ > 0) dds_delete(handle_);
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = other.handle_;
    other.handle_ = 0;
  }
  return *this;
}

std::string config_xml(const std::string& config) {
  if (config.empty() || config.front() == '<') return config;
  std::ifstream in(config);
  if (!in)
    throw InputError(
        config, "cannot read this Cyclone DDS configuration (see deploy/cyclonedds/ for examples)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

namespace {

dds_entity_t created(dds_entity_t handle, const std::string& what) {
  check(handle, what);
  return handle;
}

struct Qos {
  dds_qos_t* qos;
  explicit Qos(dds_qos_t* q) : qos(q) {}
  ~Qos() { dds_delete_qos(qos); }
};

std::shared_ptr<Entity> configured_domain(std::uint32_t id, const std::string& config) {
  static std::mutex mutex;
  static std::map<std::uint32_t, std::weak_ptr<Entity>> domains;
  std::lock_guard lock(mutex);
  if (auto shared = domains[id].lock()) return shared;
  const std::string xml = config_xml(config);
  const dds_entity_t domain = dds_create_domain(id, xml.c_str());
  // Made outside this layer (by CYCLONEDDS_URI and an earlier participant): use it as it is.
  if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) return nullptr;
  if (domain < 0) {
    throw InputError(
        config.front() == '<' ? "the Cyclone DDS configuration" : config,
        std::string("Cyclone DDS refused it (") + dds_strretcode(domain) +
            "; its own message above names the element); deploy/cyclonedds/ has working ones");
  }
  auto shared = std::make_shared<Entity>(domain);
  domains[id] = shared;
  return shared;
}

}  // namespace

Participant::Participant(const FleetSettings& settings) : settings_(settings) {
  if (!settings.config.empty()) domain_ = configured_domain(settings.domain, settings.config);
  Qos security(dds_create_qos());
  if (settings.secure()) FleetCredentials(settings.credentials).apply_to(security.qos);
  const dds_entity_t participant = dds_create_participant(settings.domain, security.qos, nullptr);
  if (participant < 0 && settings.secure()) {
    throw InputError(settings.credentials,
                     std::string("Cyclone DDS Security refused these credentials (") +
                         dds_strretcode(participant) +
                         "; its message above says why: an expired or revoked certificate, or "
                         "permissions not signed by the fleet's permissions CA)");
  }
  participant_ = Entity(
      created(participant, "creating a participant in domain " + std::to_string(settings.domain)));
  Qos partition(dds_create_qos());
  dds_qset_partition1(partition.qos, settings.fleet.c_str());
  publisher_ = Entity(created(dds_create_publisher(participant_.get(), partition.qos, nullptr),
                              "creating a publisher"));
  subscriber_ = Entity(created(dds_create_subscriber(participant_.get(), partition.qos, nullptr),
                               "creating a subscriber"));
}

dds_entity_t create_topic(const Participant& participant, const char* name,
                          const dds_topic_descriptor_t& descriptor, dds_qos_t* qos) {
  Qos owned(qos);
  return created(dds_create_topic(participant.get(), &descriptor, name, owned.qos, nullptr),
                 std::string("creating topic ") + name);
}

dds_entity_t create_writer(const Participant& participant, dds_entity_t topic, dds_qos_t* qos,
                           const char* name) {
  Qos owned(qos);
  return created(dds_create_writer(participant.publisher(), topic, owned.qos, nullptr),
                 std::string("creating a writer of ") + name);
}

dds_entity_t create_reader(const Participant& participant, dds_entity_t topic, dds_qos_t* qos,
                           const char* name) {
  Qos owned(qos);
  return created(dds_create_reader(participant.subscriber(), topic, owned.qos, nullptr),
                 std::string("creating a reader of ") + name);
}

std::uint32_t matched_publications(dds_entity_t reader) {
  dds_subscription_matched_status_t status{};
  check(dds_get_subscription_matched_status(reader, &status), "reading the matched status");
  return status.current_count;
}

std::uint32_t matched_subscriptions(dds_entity_t writer) {
  dds_publication_matched_status_t status{};
  check(dds_get_publication_matched_status(writer, &status), "reading the matched status");
  return status.current_count;
}

WaitSet::WaitSet(const Participant& participant)
    : waitset_(created(dds_create_waitset(participant.get()), "creating a waitset")),
      guard_(created(dds_create_guardcondition(participant.get()), "creating a guard condition")) {
  check(dds_waitset_attach(waitset_.get(), guard_.get(), guard_.get()),
        "attaching a guard condition");
}

void WaitSet::attach_reader(dds_entity_t reader) {
  // A read condition stays triggered while samples are unread, unlike the data-available status.
  const dds_entity_t condition =
      created(dds_create_readcondition(reader, DDS_ANY_STATE), "creating a read condition");
  conditions_.emplace_back(condition);
  check(dds_waitset_attach(waitset_.get(), condition, reader), "attaching a reader");
}

bool WaitSet::wait(std::chrono::nanoseconds timeout) {
  const dds_return_t n =
      dds_waitset_wait(waitset_.get(), nullptr, 0, timeout.count() > 0 ? timeout.count() : 0);
  check(n, "waiting");
  bool triggered = false;
  check(dds_take_guardcondition(guard_.get(), &triggered), "resetting a guard condition");
  return n > 0;
}

void WaitSet::wake() { dds_set_guardcondition(guard_.get(), true); }

}  // namespace seek::telemetry
