// shared GoogleTest main: installs an spdlog sink under which any warning or error logged by the
// code under test fails the running test (the MuJoCo habit: a warning is a failure)
#include <gtest/gtest.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <mutex>
#include <string>

namespace {

class FailOnWarningSink : public spdlog::sinks::base_sink<std::mutex> {
 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (msg.level >= spdlog::level::warn) {
      const std::string text(msg.payload.data(), msg.payload.size());
      ADD_FAILURE() << "logged " << spdlog::level::to_string_view(msg.level).data() << ": " << text;
    }
  }
  void flush_() override {}
};

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  auto logger = std::make_shared<spdlog::logger>("dcada", std::make_shared<FailOnWarningSink>());
  logger->set_level(spdlog::level::info);
  spdlog::set_default_logger(logger);
  return RUN_ALL_TESTS();
}
