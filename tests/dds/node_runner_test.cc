// the node runner kit in one process: a waitset thread takes every sample of a wake-up into
// reused buffers, wakes on matching, deadlines and stop (a guard condition, and SIGTERM through
// StopSignal), without listeners. Two participants of one domain: local delivery, no network.
#include "common/dds/node_runner.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/config/transport.h"
#include "common/dds/stop_signal.h"
#include "dcada.h"

namespace dcada::dds {
namespace {

using namespace std::chrono_literals;
using Clock = NodeRunner::Clock;

std::uint32_t UnitDomain(int offset) {
  return 90 + static_cast<std::uint32_t>((getpid() + offset) % 10);
}

std::string UniqueTopic(const char* what) {
  return std::string("dcada_test_runner_") + what + "_" + std::to_string(getpid());
}

QosPtr KeepAll() {
  config::QosProfile p;
  p.reliability = config::Reliability::kReliable;
  p.history_depth = 0;
  p.durability = config::Durability::kVolatile;
  p.max_blocking_ms = 1000;
  return MakeQos(p);
}

// a writer's participant and a reader's participant in one domain of the test's own
class RunnerTest : public ::testing::Test {
 protected:
  RunnerTest()
      : domain_(UnitDomain(0)),
        writer_side_(domain_, config::TransportProfileXml("loopback")),
        reader_side_(Check(dds_create_participant(domain_, nullptr, nullptr), "participant")),
        qos_(KeepAll()) {}

  dds_entity_t Topic(dds_entity_t participant, const std::string& name) {
    return MakeTopic(participant, &dcada_dds_Observation_desc, name);
  }

  // a writer of `name` matched with `reader`, waited for on the runner's status conditions
  std::unique_ptr<Writer> MatchedWriter(const std::string& name, NodeRunner* runner,
                                        const SampleReader& reader) {
    runner->WatchSubscriptionMatched(reader.get());
    auto writer = std::make_unique<Writer>(writer_side_.get(), Topic(writer_side_.get(), name),
                                           &dcada_dds_Observation_desc, qos_.get());
    const auto deadline = Clock::now() + 10s;
    while ((reader.matched() < 1 || writer->matched() < 1) && Clock::now() < deadline &&
           runner->Wait(deadline) != NodeRunner::Wake::kStopped) {
    }
    runner->UnwatchMatches();
    return writer;
  }

  std::uint32_t domain_;
  Participant writer_side_;
  Entity reader_side_;
  QosPtr qos_;
};

TEST_F(RunnerTest, OneWakeUpTakesEverySampleOnTheWaitingThreadIntoReusedBuffers) {
  const std::string name = UniqueTopic("obs");
  std::vector<int> steps;
  std::set<const void*> buffers;
  std::set<std::thread::id> threads;
  SampleReader reader(reader_side_.get(), Topic(reader_side_.get(), name),
                      &dcada_dds_Observation_desc, qos_.get(), [&](const void* s) {
                        const auto& o = *static_cast<const dcada_dds_Observation*>(s);
                        steps.push_back(o.step);
                        buffers.insert(o.values._buffer);
                        threads.insert(std::this_thread::get_id());
                      });
  NodeRunner runner(reader_side_.get());
  runner.Add(&reader);
  const std::unique_ptr<Writer> writer = MatchedWriter(name, &runner, reader);
  ASSERT_EQ(reader.matched(), 1U);

  std::vector<float> values(70, 0.5F);
  for (int round = 0; round < 2; ++round) {
    for (int i = 0; i < 40; ++i) {
      dcada_dds_Observation o{};
      o.step = round * 40 + i;
      o.values._length = o.values._maximum = static_cast<std::uint32_t>(values.size());
      o.values._buffer = values.data();
      writer->Write(&o);
    }
    // local delivery is done when Write returns: one wake-up takes all 40
    ASSERT_EQ(runner.Wait(Clock::now() + 5s), NodeRunner::Wake::kEvent);
    EXPECT_EQ(runner.taken(), 40U);
  }
  std::vector<int> expected(80);
  for (int i = 0; i < 80; ++i) expected[static_cast<std::size_t>(i)] = i;
  EXPECT_EQ(steps, expected);
  EXPECT_EQ(reader.taken(), 80U);
  // 80 samples went through kBatch reused samples: their value buffers were allocated once
  EXPECT_EQ(buffers.size(), static_cast<std::size_t>(SampleReader::kBatch));
  EXPECT_EQ(threads, std::set<std::thread::id>{std::this_thread::get_id()});
  EXPECT_EQ(runner.Wait(Clock::now() + 50ms), NodeRunner::Wake::kTimeout);
}

TEST_F(RunnerTest, ACallbacksExceptionIsTheWakeUpsFailure) {
  const std::string name = UniqueTopic("throw");
  int seen = 0;
  SampleReader reader(reader_side_.get(), Topic(reader_side_.get(), name),
                      &dcada_dds_Observation_desc, qos_.get(), [&](const void*) {
                        if (++seen == 1) throw std::runtime_error("robot 9: a bad sample");
                      });
  NodeRunner runner(reader_side_.get());
  runner.Add(&reader);
  const std::unique_ptr<Writer> writer = MatchedWriter(name, &runner, reader);
  ASSERT_EQ(reader.matched(), 1U);
  for (int i = 0; i < 3; ++i) {
    dcada_dds_Observation o{};
    o.step = i;
    writer->Write(&o);
  }
  EXPECT_EQ(runner.Wait(Clock::now() + 5s), NodeRunner::Wake::kFailed);
  EXPECT_EQ(runner.failure(), "robot 9: a bad sample");
  // the samples taken with the bad one are gone with it; none is handed twice
  EXPECT_EQ(runner.Wait(Clock::now() + 100ms), NodeRunner::Wake::kTimeout);
  EXPECT_EQ(seen, 1);
}

TEST_F(RunnerTest, ADeadlineEndsTheWaitAndAStopEndsEveryWait) {
  NodeRunner runner(reader_side_.get());
  const auto start = Clock::now();
  EXPECT_EQ(runner.Wait(start + 80ms), NodeRunner::Wake::kTimeout);
  EXPECT_GE(Clock::now() - start, 80ms);
  EXPECT_LT(Clock::now() - start, 2s);
  EXPECT_EQ(runner.Wait(start), NodeRunner::Wake::kTimeout);  // passed already: no wait
  EXPECT_FALSE(runner.stopped());
  std::thread stopper([&] {
    std::this_thread::sleep_for(50ms);
    runner.Stop();
  });
  EXPECT_EQ(runner.Wait(Clock::time_point::max()), NodeRunner::Wake::kStopped);
  stopper.join();
  EXPECT_TRUE(runner.stopped());
  EXPECT_EQ(runner.Wait(Clock::time_point::max()), NodeRunner::Wake::kStopped);
}

TEST(DdsDeadlineTest, NeverPassedAndAhead) {
  EXPECT_EQ(DdsDeadline(Clock::time_point::max()), DDS_NEVER);
  // a passed deadline is "now"
  const dds_time_t before = dds_time();
  const dds_time_t passed = DdsDeadline(Clock::now() - 1s);
  const dds_time_t after = dds_time();
  EXPECT_GE(passed, before);
  EXPECT_LE(passed, after);
  // one ahead is as far ahead on Cyclone's clock
  const dds_time_t ahead = DdsDeadline(Clock::now() + 2s);
  const dds_time_t later = dds_time();
  EXPECT_GE(ahead - after, DDS_SECS(2));
  EXPECT_LE(ahead - later, DDS_SECS(2));
}

// in a child process of its own (no thread exists before StopSignal there): a SIGTERM to the
// process wakes the runner's wait as a stop
void StopBySigterm() {
  const StopSignal signals;
  const std::uint32_t domain = UnitDomain(5);
  Participant p(domain, config::TransportProfileXml("loopback"));
  NodeRunner runner(p.get());
  std::thread killer([] {
    std::this_thread::sleep_for(100ms);
    ::kill(::getpid(), SIGTERM);
  });
  const NodeRunner::Wake wake = runner.Wait(Clock::now() + 20s);
  killer.join();
  std::cerr << "wake " << static_cast<int>(wake) << " signal " << StopSignal::Received()
            << std::endl;
  std::exit(wake == NodeRunner::Wake::kStopped && StopSignal::Received() == SIGTERM ? 0 : 3);
}

TEST(StopSignalTest, SigtermWakesTheRunnerAsAStop) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(StopBySigterm(), ::testing::ExitedWithCode(0), "wake 2 signal 15");
}

}  // namespace
}  // namespace dcada::dds
