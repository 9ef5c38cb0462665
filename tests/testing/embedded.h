// The embedded services (all three in-process, on loopback ports) for tests that need a live
// planner, simulator and grounder.
#ifndef SYMBOLIZER_TESTS_TESTING_EMBEDDED_H_
#define SYMBOLIZER_TESTS_TESTING_EMBEDDED_H_

#include <memory>
#include <utility>

#include "gtest/gtest.h"
#include "server/embedded/embedded_services.h"

namespace symbolizer::testing {

// Null, with a test failure saying why, when they cannot start.
inline std::unique_ptr<server::EmbeddedServices> StartEmbedded(
    server::EmbeddedOptions options = {}) {
  absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> services =
      server::EmbeddedServices::Start(std::move(options));
  EXPECT_TRUE(services.ok()) << services.status();
  return services.ok() ? *std::move(services) : nullptr;
}

}  // namespace symbolizer::testing

#endif  // SYMBOLIZER_TESTS_TESTING_EMBEDDED_H_
