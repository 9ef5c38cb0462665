// symbolizer-grounder: the GroundingService over one backend (--backend NAME).
#include <cstdio>
#include <memory>
#include <string>

#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/grounding/grounder_factory.h"
#include "core/util/build_info.h"
#include "server/common/main_util.h"
#include "server/grounding/grounder_flags.h"
#include "server/grounding/grounding_service.h"

int main(int argc, char** argv) {
  using namespace symbolizer;
  server::ServerRunner::BlockShutdownSignals();
  SetVersionFlagText("symbolizer-grounder");
  absl::SetProgramUsageMessage(absl::StrCat("symbolizer-grounder --listen HOST:PORT [--backend ",
                                            absl::StrJoin(GrounderBackends().Names(), "|"),
                                            "]: the grounding service"));
  absl::ParseCommandLine(argc, argv);
  const GrounderConfig config = server::GrounderConfigFromFlags();
  absl::StatusOr<std::unique_ptr<Grounder>> grounder = MakeGrounder(config);
  absl::StatusOr<GrounderDescription> description =
      grounder.ok() ? DescribeGrounder(config) : grounder.status();
  if (!description.ok()) {
    std::fprintf(stderr, "symbolizer-grounder: %s\n",
                 std::string(description.status().message()).c_str());
    return 2;
  }
  server::ServerRunner runner(
      server::ServerOptionsFromFlags("127.0.0.1:50053", server::kRequestMessageBytes));
  server::GroundingServiceImpl service(**grounder, runner.metrics(),
                                       server::DescribedAs(*std::move(description)));
  runner.AddService(&service, server::kGroundingServiceName);
  return server::ServeUntilSignal(runner, "symbolizer-grounder");
}
