// The PDDL parser and grounder: any text as a domain; as a problem over the
// blocks domain; and when both parse, grounding under a small binding budget.
#include <cstddef>
#include <cstdint>

#include "core/pddl/grounded_task.h"
#include "core/pddl/pddl.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

constexpr char kBlocks[] =
    "(define (domain blocks) (:requirements :strips :typing "
    ":negative-preconditions)\n"
    " (:types block)\n"
    " (:predicates (on ?x - block ?y - block) (clear ?x - block) (handempty))\n"
    " (:action stack :parameters (?x - block ?y - block)\n"
    "  :precondition (and (clear ?x) (clear ?y) (not (= ?x ?y)) (handempty))\n"
    "  :effect (and (on ?x ?y) (not (clear ?y)))))";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace symbolizer::pddl;
  const absl::string_view text = symbolizer::fuzz::Bytes(data, size);
  GroundOptions options;
  options.max_bindings = 10'000;
  if (absl::StatusOr<Domain> domain = ParseDomain(text); domain.ok()) {
    (void)domain->vocabulary().Validate();
  }
  static const Domain* blocks = new Domain(*ParseDomain(kBlocks));
  if (absl::StatusOr<Problem> problem = ParseProblem(text, *blocks); problem.ok()) {
    if (absl::StatusOr<GroundedTask> task = Ground(*blocks, *problem, options); task.ok()) {
      (void)MakeTaskInfo(*blocks, *problem, *task);
    }
  }
  return 0;
}
