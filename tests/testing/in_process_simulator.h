// A real simulator service with every built-in world, served on a loopback port from the test's
// own process, so the test can read its metrics directly.
#ifndef SYMBOLIZER_TESTS_TESTING_IN_PROCESS_SIMULATOR_H_
#define SYMBOLIZER_TESTS_TESTING_IN_PROCESS_SIMULATOR_H_

#include <memory>
#include <string>
#include <utility>

#include "server/common/server_runner.h"
#include "server/simulator/simulator_service.h"
#include "sim/simulator.h"

namespace symbolizer::testing {

class InProcessSimulator {
 public:
  explicit InProcessSimulator(server::ServerOptions options = {}) {
    sim::RegisterBuiltinWorlds(registry_);
    simulator_ = std::make_unique<sim::Simulator>(registry_);
    runner_ = std::make_unique<server::ServerRunner>(std::move(options));
    service_ = std::make_unique<server::SimulatorServiceImpl>(*simulator_, runner_->metrics());
    runner_->AddService(service_.get(), server::kSimulatorServiceName);
    status_ = runner_->Start();
  }
  // Start()'s status: OK when it serves.
  const absl::Status& status() const { return status_; }
  std::string address() const { return runner_->address(); }
  const server::Metrics& metrics() const { return runner_->metrics(); }

 private:
  sim::WorldRegistry registry_;
  std::unique_ptr<sim::Simulator> simulator_;
  std::unique_ptr<server::ServerRunner> runner_;
  std::unique_ptr<server::SimulatorServiceImpl> service_;
  absl::Status status_;
};

}  // namespace symbolizer::testing

#endif  // SYMBOLIZER_TESTS_TESTING_IN_PROCESS_SIMULATOR_H_
