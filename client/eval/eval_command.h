// `symbolizer eval`: the evaluation harness's command-line entry point, in-process (no services
// needed). Subcommands:
//   eval prodg     --domain FILE --pairs FILE [--format text|json]
//   eval planning  --suite NAME [--engine E] [--grounding oracle|noisy|vlm]
//                  [--noise-rates 0,0.05,...] [--seed S] [--out DIR]
//                  [--baseline symbolizer,vlm-plan,vlm-heuristic]
//   eval grounding [--data DIR] [--domains a,b] [--grounding oracle|noisy|vlm] [--out DIR]
//   eval execution [--suite NAME] [--disturbances 0,0.1,...] [--noise-rates 0,0.05,...] [--seed S]
//                  [--out DIR]   (open vs closed loop; docs/execution.md)
// (VLM settings spelled as `symbolizer ground` spells them: --provider --base-url --model ...)
// See docs/eval.md. Exit code: 0 done, 1 a planning instance failed or an instance could not be
// grounded, 2 bad input.
#ifndef SYMBOLIZER_CLIENT_EVAL_EVAL_COMMAND_H_
#define SYMBOLIZER_CLIENT_EVAL_EVAL_COMMAND_H_

namespace symbolizer::cli {

// argv[0] is "eval", argv[1] the subcommand.
int RunEvalCommand(int argc, char** argv);

}  // namespace symbolizer::cli

#endif  // SYMBOLIZER_CLIENT_EVAL_EVAL_COMMAND_H_
