// PDDL tasks that stress the simulator, shared by the server and integration
// hardening tests.
#ifndef SYMBOLIZER_TESTS_SERVER_HARDENING_TASKS_H_
#define SYMBOLIZER_TESTS_SERVER_HARDENING_TASKS_H_

#include <string>

#include "absl/strings/str_cat.h"
#include "core/task/task.h"

namespace symbolizer::testing {

// `n` clear blocks: every ordered pair (a block onto itself too) can be
// stacked, so the state with every atom set has n * n successors.
inline TaskSpec StackTask(int n) {
  std::string objects, init;
  for (int i = 0; i < n; ++i) {
    absl::StrAppend(&objects, " b", i);
    absl::StrAppend(&init, " (clear b", i, ")");
  }
  return TaskSpec{"pddl",
                  "(define (domain d) (:types block)\n"
                  " (:predicates (clear ?x - block) (on ?x - block ?y - block))\n"
                  " (:action stack :parameters (?x - block ?y - block)\n"
                  "  :precondition (and (clear ?x) (clear ?y))\n"
                  "  :effect (and (on ?x ?y) (not (clear ?y)))))",
                  absl::StrCat("(define (problem p) (:domain d) (:objects", objects,
                               " - block) (:init", init, ") (:goal (on b0 b1)))"),
                  ""};
}

// One action a(?x ?y) with precondition (q ?x) and effect (p ?x ?y) over `n` objects, all q:
// the initial state has n * n successors of n + n * n atoms each, so one state's successors
// take n^4 / 8 bytes (200 MB at n = 200) from a task spec of a few kilobytes.
inline TaskSpec WideTask(int n) {
  std::string objects, init;
  for (int i = 0; i < n; ++i) {
    absl::StrAppend(&objects, " o", i);
    absl::StrAppend(&init, " (q o", i, ")");
  }
  return TaskSpec{"pddl",
                  "(define (domain wide) (:types obj)\n"
                  " (:predicates (q ?x - obj) (p ?x - obj ?y - obj))\n"
                  " (:action a :parameters (?x - obj ?y - obj) :precondition (q ?x)\n"
                  "  :effect (p ?x ?y)))",
                  absl::StrCat("(define (problem w) (:domain wide) (:objects", objects,
                               " - obj) (:init", init, ") (:goal (p o0 o1)))"),
                  ""};
}

// A chain o0 <- o1 <- ... <- o(n-1): grounding enumerates n * n (?x, ?y) pairs
// against the static `next`, which takes far longer than any test waits (and is
// interruptible).
inline TaskSpec ChainTask(int n) {
  std::string objects, init;
  for (int i = 0; i < n; ++i) absl::StrAppend(&objects, " o", i);
  for (int i = 0; i + 1 < n; ++i) absl::StrAppend(&init, " (next o", i + 1, " o", i, ")");
  return TaskSpec{"pddl",
                  "(define (domain chain) (:predicates (at ?x) (next ?x ?y))\n"
                  " (:action step :parameters (?x ?y) :precondition (and (at "
                  "?x) (next ?x ?y))\n"
                  "  :effect (and (at ?y) (not (at ?x)))))",
                  absl::StrCat("(define (problem p) (:domain chain) (:objects", objects,
                               ") (:init (at o", n - 1, ")", init, ") (:goal (at o0)))"),
                  ""};
}

}  // namespace symbolizer::testing

#endif  // SYMBOLIZER_TESTS_SERVER_HARDENING_TASKS_H_
