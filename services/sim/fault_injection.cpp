#include "services/sim/fault_injection.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include "services/base/error.h"
#include "services/fri/packets.h"

namespace seek::sim {
namespace {

struct KindName {
  FaultSpec::Kind kind;
  std::string_view name;
  std::string_view fields;  // what it takes, for the error message
};

constexpr KindName kKinds[] = {
    {FaultSpec::Kind::kLoss, "loss", "p"},
    {FaultSpec::Kind::kBurst, "burst", "length,every"},
    {FaultSpec::Kind::kDelay, "delay", "mean[,jitter]"},
    {FaultSpec::Kind::kDuplicate, "duplicate", "p"},
    {FaultSpec::Kind::kReorder, "reorder", "p"},
    {FaultSpec::Kind::kCorrupt, "corrupt", "p"},
    {FaultSpec::Kind::kSilence, "silence", "at,for"},
    {FaultSpec::Kind::kWrongId, "wrong-id", "p"},
    {FaultSpec::Kind::kWrongSize, "wrong-size", "p"},
};

std::string usage() {
  std::string text = "expected KIND:FIELD=VALUE,... with KIND one of";
  for (const KindName& k : kKinds) {
    text += " ";
    text += k.name;
    text += ":";
    text += k.fields;
    text += ";";
  }
  text.back() = '.';
  return text + " Times in s, p a probability in [0, 1].";
}

double number(std::string_view value, const std::string& where) {
  double v = 0;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (error != std::errc() || end != value.data() + value.size() || !std::isfinite(v) || v < 0) {
    throw InputError(where, "'" + std::string(value) + "' is not a non-negative number");
  }
  return v;
}

// The size field (bytes 4..5) and the datagram id (6..7) of an FRI header.
void put_u16(std::span<std::uint8_t> bytes, std::size_t at, std::uint16_t value) {
  bytes[at] = static_cast<std::uint8_t>(value & 0xFF);
  bytes[at + 1] = static_cast<std::uint8_t>(value >> 8);
}

// Offset of the measured TCP frame's x translation in a measurement (FRI.md: msrCartPos at
// 244, translation x at index 3).
constexpr std::size_t kMeasuredX = 244 + 3 * 4;

}  // namespace

std::string_view to_string(FaultSpec::Kind kind) {
  for (const KindName& k : kKinds) {
    if (k.kind == kind) return k.name;
  }
  return "unknown";
}

FaultSpec parse_fault(std::string_view text, const std::string& where) {
  FaultSpec spec;
  spec.text = std::string(text);
  const std::size_t colon = text.find(':');
  const std::string_view name = text.substr(0, colon);
  const KindName* kind = nullptr;
  for (const KindName& k : kKinds) {
    if (k.name == name) kind = &k;
  }
  if (!kind) throw InputError(where, "unknown fault '" + std::string(name) + "'; " + usage());
  spec.kind = kind->kind;
  std::string_view rest = colon == std::string_view::npos ? "" : text.substr(colon + 1);
  bool have_p = false, have_length = false, have_every = false, have_mean = false, have_at = false,
       have_for = false;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string_view field = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? "" : rest.substr(comma + 1);
    const std::size_t equals = field.find('=');
    if (equals == std::string_view::npos) {
      throw InputError(where, "'" + std::string(field) + "' in '" + spec.text +
                                  "' is not FIELD=VALUE; " + usage());
    }
    const std::string_view key = field.substr(0, equals);
    const std::string at = where + " " + spec.text + ": " + std::string(key);
    const double value = number(field.substr(equals + 1), at);
    if (key == "p" && kind->fields == "p") {
      if (value > 1) throw InputError(at, "a probability must be at most 1");
      spec.probability = value;
      have_p = true;
    } else if (key == "length" && spec.kind == FaultSpec::Kind::kBurst) {
      if (value < 1 || value > 100000 || value != std::floor(value))
        throw InputError(at, "expected a whole number of packets, 1 to 100000");
      spec.length = static_cast<int>(value);
      have_length = true;
    } else if (key == "every" && spec.kind == FaultSpec::Kind::kBurst) {
      spec.every = value;
      have_every = value > 0;
      if (!have_every) throw InputError(at, "expected a positive interval");
    } else if (key == "mean" && spec.kind == FaultSpec::Kind::kDelay) {
      spec.mean = value;
      have_mean = true;
    } else if (key == "jitter" && spec.kind == FaultSpec::Kind::kDelay) {
      spec.jitter = value;
    } else if (key == "at" && spec.kind == FaultSpec::Kind::kSilence) {
      spec.at = value;
      have_at = true;
    } else if (key == "for" && spec.kind == FaultSpec::Kind::kSilence) {
      spec.duration = value;
      have_for = value > 0;
      if (!have_for) throw InputError(at, "expected a positive duration");
    } else {
      throw InputError(at, "not a field of " + std::string(kind->name) + " (it takes " +
                               std::string(kind->fields) + ")");
    }
  }
  const bool complete = kind->fields == "p"                    ? have_p
                        : spec.kind == FaultSpec::Kind::kBurst ? have_length && have_every
                        : spec.kind == FaultSpec::Kind::kDelay ? have_mean
                                                               : have_at && have_for;
  if (!complete) {
    throw InputError(where + " " + spec.text, "missing a field: " + std::string(kind->name) +
                                                  " takes " + std::string(kind->fields));
  }
  if (spec.kind == FaultSpec::Kind::kDelay && spec.jitter > spec.mean) {
    throw InputError(where + " " + spec.text + ": jitter",
                     "at most the mean: an answer cannot arrive before it was sent");
  }
  return spec;
}

FaultInjector::FaultInjector(std::vector<FaultSpec> faults, std::uint64_t seed)
    : faults_(std::move(faults)),
      random_(seed ^ 0x9E3779B97F4A7C15ULL),
      held_(fri::kMeasurementSize) {
  for (const FaultSpec& f : faults_) description_ += (description_.empty() ? "" : " ") + f.text;
}

void FaultInjector::begin_period(double command_time, double period) {
  if (command_time == 0) {
    next_burst_ = 0;  // bursts are timed from each trial's command mode
    silence_over_ = silence_over_ || silence_started_;  // the silent trial has ended
  }
  command_time_ = command_time;
  period_ = period;
  if (holding_) {
    due_ready_ = true;  // the held measurement goes out after this period's
    holding_ = false;
  }
}

int FaultInjector::outgoing(std::span<std::uint8_t> m) {
  int copies = 1;
  damaged_ = false;
  for (const FaultSpec& f : faults_) {
    switch (f.kind) {
      case FaultSpec::Kind::kLoss:
        if (chance(f.probability)) copies = 0;
        break;
      case FaultSpec::Kind::kBurst:
        if (command_time_ > 0 && burst_left_ == 0 && command_time_ >= next_burst_ + f.every) {
          next_burst_ = command_time_;
          burst_left_ = f.length;
        }
        if (burst_left_ > 0) {
          --burst_left_;
          copies = 0;
        }
        break;
      case FaultSpec::Kind::kDuplicate:
        if (copies == 1 && chance(f.probability)) copies = 2;
        break;
      case FaultSpec::Kind::kReorder:
        if (copies == 1 && !due_ready_ && !holding_ && chance(f.probability)) {
          std::memcpy(held_.data(), m.data(), held_.size());
          holding_ = true;
          copies = 0;
        }
        break;
      case FaultSpec::Kind::kCorrupt:
        if (copies > 0 && chance(f.probability)) {
          ++injected_;
          damaged_ = true;
          switch (random_.below(4)) {
            case 0:
              put_u16(m, 4, static_cast<std::uint16_t>(fri::kMeasurementSize ^ 0x0100));
              break;
            case 1:
              put_u16(m, 6, 0x2106);  // one bit off the measurement id
              break;
            case 2: {  // the sequence counter, one bit flipped
              m[1] ^= 0x40;
              break;
            }
            default: {
              const float nan = std::numeric_limits<float>::quiet_NaN();
              std::memcpy(m.data() + kMeasuredX, &nan, sizeof nan);
              break;
            }
          }
        }
        break;
      default:
        break;
    }
  }
  if (copies != 1) ++injected_;
  return copies;
}

std::span<const std::uint8_t> FaultInjector::held() {
  if (!due_ready_) return {};
  due_ready_ = false;
  ++injected_;
  return held_;
}

std::size_t FaultInjector::incoming(std::span<std::uint8_t> answer, std::size_t size,
                                    double* delay) {
  *delay = 0;
  for (const FaultSpec& f : faults_) {
    switch (f.kind) {
      case FaultSpec::Kind::kDelay:
        *delay += f.mean + f.jitter * (2 * random_.uniform() - 1);
        ++injected_;
        break;
      case FaultSpec::Kind::kSilence:
        // Once per session: a remote that falls silent, then returns for good.
        if (command_time_ >= f.at + f.duration) silence_over_ = true;
        if (!silence_over_ && command_time_ >= f.at) {
          silence_started_ = true;
          *delay = -1;
          ++injected_;
          return size;
        }
        break;
      case FaultSpec::Kind::kWrongId:
        if (chance(f.probability)) {
          put_u16(answer, 6, 0x1006);
          ++injected_;
        }
        break;
      case FaultSpec::Kind::kWrongSize:
        if (chance(f.probability)) {
          ++injected_;
          return size - 4;
        }
        break;
      default:
        break;
    }
  }
  return size;
}

}  // namespace seek::sim
