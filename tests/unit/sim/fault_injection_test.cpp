// The fault specifications: each kind parses, every malformed one is refused naming the field
// and what was expected; the injector is seeded and does what its kind says.

#include "services/sim/fault_injection.h"

#include <gtest/gtest.h>

#include <array>

#include "services/base/error.h"
#include "services/fri/packets.h"

namespace seek::sim {
namespace {

TEST(FaultSpec, EveryKindParses) {
  EXPECT_EQ(parse_fault("loss:p=0.01").probability, 0.01);
  const FaultSpec burst = parse_fault("burst:length=10,every=2");
  EXPECT_EQ(burst.length, 10);
  EXPECT_EQ(burst.every, 2);
  const FaultSpec delay = parse_fault("delay:mean=0.0003,jitter=0.0002");
  EXPECT_EQ(delay.mean, 0.0003);
  EXPECT_EQ(delay.jitter, 0.0002);
  const FaultSpec silence = parse_fault("silence:at=1.5,for=0.3");
  EXPECT_EQ(silence.at, 1.5);
  EXPECT_EQ(silence.duration, 0.3);
  for (const char* p :
       {"duplicate:p=0.1", "reorder:p=0.1", "corrupt:p=0.1", "wrong-id:p=0.1", "wrong-size:p=0.1"})
    EXPECT_EQ(parse_fault(p).probability, 0.1) << p;
}

TEST(FaultSpec, MalformedSpecificationsNameTheFieldAndWhatIsExpected) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"lose:p=0.1", "unknown fault 'lose'"},
      {"loss", "missing a field: loss takes p"},
      {"loss:p=2", "--fault loss:p=2: p: a probability must be at most 1"},
      {"loss:p=-1", "is not a non-negative number"},
      {"loss:p=x", "'x' is not a non-negative number"},
      {"loss:q=0.1", "q: not a field of loss (it takes p)"},
      {"burst:length=2.5,every=1", "length: expected a whole number"},
      {"burst:length=3", "missing a field: burst takes length,every"},
      {"delay:mean=0.001,jitter=0.002", "jitter: at most the mean"},
      {"silence:at=1,for=0", "for: expected a positive duration"},
      {"loss:p", "'p' in 'loss:p' is not FIELD=VALUE"},
  };
  for (const auto& [text, expected] : cases) {
    try {
      parse_fault(text);
      ADD_FAILURE() << text << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
          << text << ": " << e.what();
    }
  }
}

TEST(FaultInjector, ABurstLosesItsLengthOnceItsIntervalIntoCommandMode) {
  FaultInjector faults({parse_fault("burst:length=5,every=0.1")}, 1);
  std::array<std::uint8_t, fri::kMeasurementSize> m{};
  int lost = 0, first_lost = -1;
  for (int i = 1; i <= 150; ++i) {
    faults.begin_period(i * 0.001, 0.001);
    if (faults.outgoing(m) == 0) {
      ++lost;
      if (first_lost < 0) first_lost = i;
    }
  }
  EXPECT_EQ(lost, 5);
  EXPECT_EQ(first_lost, 100);
}

TEST(FaultInjector, AReorderedMeasurementComesOutAfterTheNextOne) {
  FaultInjector faults({parse_fault("reorder:p=1")}, 1);
  std::array<std::uint8_t, fri::kMeasurementSize> first{}, second{};
  first[0] = 1;
  second[0] = 2;
  faults.begin_period(0.001, 0.001);
  EXPECT_EQ(faults.outgoing(first), 0);
  EXPECT_TRUE(faults.held().empty());
  faults.begin_period(0.002, 0.001);
  EXPECT_EQ(faults.outgoing(second), 1);  // one held at a time: this one goes out
  const auto held = faults.held();
  ASSERT_EQ(held.size(), fri::kMeasurementSize);
  EXPECT_EQ(held[0], 1);
}

TEST(FaultInjector, CorruptedMeasurementsNeverDecode) {
  FaultInjector faults({parse_fault("corrupt:p=1")}, 3);
  fri::Measurement m;
  m.header.send_sequence = 100;
  int decoded_with_other_sequence = 0;
  for (int i = 0; i < 64; ++i) {
    std::array<std::uint8_t, fri::kMeasurementSize> bytes{};
    fri::encode(m, bytes);
    faults.begin_period(0, 0.001);
    ASSERT_EQ(faults.outgoing(bytes), 1);
    fri::Measurement out;
    if (fri::decode(bytes, &out) == fri::DecodeError::kNone) {
      // Only a flipped sequence counter decodes; the remote's sequence check drops it.
      EXPECT_NE(out.header.send_sequence, 100);
      ++decoded_with_other_sequence;
    }
  }
  EXPECT_GT(decoded_with_other_sequence, 0);
  EXPECT_LT(decoded_with_other_sequence, 64);
}

TEST(FaultInjector, SilenceDropsEveryAnswerInItsWindowOnly) {
  FaultInjector faults({parse_fault("silence:at=0.01,for=0.005")}, 1);
  std::array<std::uint8_t, fri::kCommandSize> answer{};
  int silent = 0;
  for (int i = 1; i <= 30; ++i) {
    faults.begin_period(i * 0.001, 0.001);
    double delay = 0;
    faults.incoming(answer, answer.size(), &delay);
    silent += delay < 0;
  }
  EXPECT_EQ(silent, 5);
}

}  // namespace
}  // namespace seek::sim
