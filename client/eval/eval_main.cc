// `symbolizer-eval`: the evaluation harness as its own binary (same as `symbolizer eval`), so the
// harness runs without the gRPC CLI: symbolizer-eval prodg|planning|grounding [flags].
#include "client/eval/eval_command.h"

int main(int argc, char** argv) {
  // RunEvalCommand expects argv[0] == "eval" and the subcommand next, as `symbolizer eval` passes.
  return symbolizer::cli::RunEvalCommand(argc, argv);
}
