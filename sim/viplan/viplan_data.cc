// ViPlan's Blocksworld and Household domains and their "simple" problem splits
// (merlerm/ViPlan, MIT-style licence, data only), verbatim. Generated from shared/data/viplan.
#include "sim/viplan/viplan_data.h"

namespace symbolizer::sim::viplan {

absl::string_view ViplanBlocksDomain() {
  return R"pddl((define (domain blocksworld)
  (:requirements :strips :typing :negative-preconditions :conditional-effects :equality)
  (:types
    block column
  )

  (:predicates
    (on ?b1 - block ?b2 - block) ;; block b1 is on block b2
    (inColumn ?b - block ?c - column) ;; block b is in column c
    (clear ?b - block) ;; block b is clear (i.e., nothing is on top of it)
    (rightOf ?c1 - column ?c2 - column) ;; column c1 is to the right of column c2
    (leftOf ?c1 - column ?c2 - column) ;; column c1 is to the left of column c2
  )

  (:action moveBlock
    :parameters (?b1 - block ?c1 - column) ;; move block b1 to column c1
    :precondition (and (clear ?b1) (not (inColumn ?b1 ?c1))) ;; block b1 must be clear and not already in column c1
    :effect (and
      (forall
        (?b2 - block) ;; for all blocks b2
        (and
          (when
            (on ?b1 ?b2)
            (and (not (on ?b1 ?b2)) (clear ?b2)) ;; if block b1 was on block b2, then b1 is no longer on b2 and b2 is clear
          )
          (when
            (and (inColumn ?b2 ?c1) (clear ?b2) (not (= ?b2 ?b1)))
            (and (on ?b1 ?b2) (not (clear ?b2))) ;; if another block b2 was in the column c1 where b1 is moving and b2 was clear, then b1 is now on b2 and b2 is no longer clear
          )
        )
      )

      (forall
        (?c2 - column) ;; for all columns c2
        (when
          (inColumn ?b1 ?c2)
          (not (inColumn ?b1 ?c2))) ;; if block b1 was in column c2, then b1 is no longer in c2
      ) 
      
      (inColumn ?b1 ?c1) ;; block b1 is now in column c1
      (clear ?b1) ;; block b1 is now clear (as it must be if it was moved)
    )
  )
))pddl";
}

absl::string_view ViplanHouseholdDomain() {
  return R"pddl((define (domain igibson)
    (:requirements :strips :typing :negative-preconditions :conditional-effects :equality)

    (:types
        container movable - object
        sliceable slicer - movable
    )

    (:predicates

        ;; Agent predicates
        (reachable ?o - object)
        (holding ?m - movable)

        ;; Object attributes
        (open ?c - container)

        ;; Object relations
        (ontop ?o1 - object ?o2 - object) ;; no assumptions on the types of objects that can be on top or below others
        (inside ?o - object ?c - container) ;; only containers can contain objects
        (nextto ?o1 - object ?o2 - object) ;; no assumptions on the types of objects that can be next to each other

        ;; Specific object attributes
        (sliced ?s - sliceable) ;; (e.g. sliced tomato)
    )

    (:action grasp
        :parameters (?m - movable)
        :precondition (and
            (reachable ?m)
            (forall
                (?x - movable)
                (not (holding ?x))) ;; Agent must not be holding anything
            ;;(forall
            ;;    (?x - movable)
            ;;    (not (ontop ?x ?m))) ;; Can't grasp an object that has something on top of it
        )
        :effect (and
            (holding ?m)
            ;;(not (reachable ?m)) ;; not sure if necessary
            (forall
                (?y - object)
                (and
                    (not (ontop ?m ?y)) ;; If grasped object is on top of something, it is no longer on top of it
                    (not (nextto ?m ?y)))) ;; Same for next to
            (forall
                (?c - container)
                (when
                    (inside ?m ?c)
                    (not (inside ?m ?c)))) ;; If m was in a container, it's not anymore
        )
    )

    (:action place-on
        :parameters (?m - movable ?o2 - object)
        :precondition (and
            (holding ?m)
            (reachable ?o2)
        )
        :effect (and
            (ontop ?m ?o2)
            (not (holding ?m))
        )
    )

    (:action place-next-to
        :parameters (?m - movable ?o2 - object)
        :precondition (and
            (holding ?m)
            (reachable ?o2)
        )
        :effect (and
            (nextto ?m ?o2) ;; this will break if we need an object to be both nextto an object inside a container and inside the container itself
            (not (holding ?m))
        )
    )

    (:action place-inside
        :parameters (?m - movable ?c - container)
        :precondition (and
            (holding ?m)
            (reachable ?c)
            (open ?c)
        )
        :effect (and
            (inside ?m ?c)
            (not (holding ?m))
        )
    )

    (:action open-container
        :parameters (?c - container)
        :precondition (and
            (reachable ?c)
            (not (open ?c))
            (forall
                (?x - movable)
                (not (holding ?x))) ;; Agent must not be holding anything
        )
        :effect (and
            (open ?c)
            (forall
                (?o - object)
                (when
                    (inside ?o ?c)
                    (reachable ?o))) ;; All objects inside the container are reachable
        )
    )

    (:action close-container
        :parameters (?c - container)
        :precondition (and
            (reachable ?c)
            (open ?c)
        )
        :effect (and
            (not (open ?c))
            (forall
                (?o - object)
                (when
                    (inside ?o ?c)
                    (not (reachable ?o)))) ;; All objects inside the container are unreachable
        )
    )

    (:action navigate-to
        :parameters (?o - object)
        :precondition (and
            (not (reachable ?o))
            ;; don’t navigate-to things hidden in a closed container
            (forall
                (?c - container)
                (or
                    (not(inside ?o ?c))
                    (open ?c)
                )
            )
        )
        :effect (and
            (reachable ?o) ;; make target object reachable

            ;; Make every other object unreachable - ok
            (forall
                (?x - object)
                (when
                    (not (= ?x ?o)) ;; condition
                    (not (reachable ?x)))) ;; effect

            ;; Also, if there exists a container which is ?o and that it's open,
            ;; set the objects inside as reachable
            (forall
                (?c - container ?x - object)
                (when
                    (and
                        (= ?c ?o)
                        (open ?c)
                        (inside ?x ?c)
                    )
                    (reachable ?x)))
        )
    )

    (:action slice
        :parameters (?o - sliceable ?s - slicer)
        :precondition (and
            (holding ?s)
            (reachable ?o)
            (not (sliced ?o))
        )
        :effect (and
            (sliced ?o)
        )
    )

))pddl";
}

std::vector<NamedProblem> ViplanBlocksSimpleProblems() {
  return {
      {"simple_problem_0", R"pddl((define (problem simple_problem_0)
  (:domain blocksworld)
  
  (:objects 
    Y P R - block
    C1 C2 C3 C4 - column
  )
  
  (:init


    (clear Y)
    (clear P)
    (clear R)

    (inColumn Y C2)
    (inColumn P C1)
    (inColumn R C4)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and

      (clear Y)
      (clear P)
      (clear R)

      (inColumn Y C3)
      (inColumn P C4)
      (inColumn R C1)
    )
  )
))pddl"},
      {"simple_problem_1", R"pddl((define (problem simple_problem_1)
  (:domain blocksworld)
  
  (:objects 
    O Y B - block
    C1 C2 C3 C4 - column
  )
  
  (:init


    (clear O)
    (clear Y)
    (clear B)

    (inColumn O C1)
    (inColumn Y C2)
    (inColumn B C3)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and

      (clear O)
      (clear Y)
      (clear B)

      (inColumn O C3)
      (inColumn Y C1)
      (inColumn B C2)
    )
  )
))pddl"},
      {"simple_problem_2", R"pddl((define (problem simple_problem_2)
  (:domain blocksworld)
  
  (:objects 
    G R P - block
    C1 C2 C3 C4 - column
  )
  
  (:init


    (clear G)
    (clear R)
    (clear P)

    (inColumn G C4)
    (inColumn R C2)
    (inColumn P C1)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on P G)

      (clear R)
      (clear P)

      (inColumn G C1)
      (inColumn R C3)
      (inColumn P C1)
    )
  )
))pddl"},
      {"simple_problem_3", R"pddl((define (problem simple_problem_3)
  (:domain blocksworld)
  
  (:objects 
    O Y R - block
    C1 C2 C3 C4 - column
  )
  
  (:init

    (on R Y)

    (clear O)
    (clear R)

    (inColumn O C4)
    (inColumn Y C3)
    (inColumn R C3)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and

      (clear O)
      (clear Y)
      (clear R)

      (inColumn O C2)
      (inColumn Y C1)
      (inColumn R C4)
    )
  )
))pddl"},
      {"simple_problem_4", R"pddl((define (problem simple_problem_4)
  (:domain blocksworld)
  
  (:objects 
    G B O - block
    C1 C2 C3 C4 - column
  )
  
  (:init

    (on O B)

    (clear G)
    (clear O)

    (inColumn G C3)
    (inColumn B C1)
    (inColumn O C1)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on B G)
      (on O B)

      (clear O)

      (inColumn G C2)
      (inColumn B C2)
      (inColumn O C2)
    )
  )
))pddl"},
      {"simple_problem_5", R"pddl((define (problem simple_problem_5)
  (:domain blocksworld)
  
  (:objects 
    B R G - block
    C1 C2 C3 C4 - column
  )
  
  (:init

    (on G B)

    (clear R)
    (clear G)

    (inColumn B C4)
    (inColumn R C2)
    (inColumn G C4)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on R B)

      (clear R)
      (clear G)

      (inColumn B C3)
      (inColumn R C3)
      (inColumn G C1)
    )
  )
))pddl"},
      {"simple_problem_6", R"pddl((define (problem simple_problem_6)
  (:domain blocksworld)
  
  (:objects 
    O Y B - block
    C1 C2 C3 C4 - column
  )
  
  (:init


    (clear O)
    (clear Y)
    (clear B)

    (inColumn O C2)
    (inColumn Y C4)
    (inColumn B C3)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on B Y)

      (clear O)
      (clear B)

      (inColumn O C3)
      (inColumn Y C2)
      (inColumn B C2)
    )
  )
))pddl"},
      {"simple_problem_7", R"pddl((define (problem simple_problem_7)
  (:domain blocksworld)
  
  (:objects 
    G Y B - block
    C1 C2 C3 C4 - column
  )
  
  (:init

    (on Y G)

    (clear Y)
    (clear B)

    (inColumn G C3)
    (inColumn Y C3)
    (inColumn B C4)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on Y G)

      (clear Y)
      (clear B)

      (inColumn G C2)
      (inColumn Y C2)
      (inColumn B C3)
    )
  )
))pddl"},
      {"simple_problem_8", R"pddl((define (problem simple_problem_8)
  (:domain blocksworld)
  
  (:objects 
    B Y R - block
    C1 C2 C3 C4 - column
  )
  
  (:init


    (clear B)
    (clear Y)
    (clear R)

    (inColumn B C4)
    (inColumn Y C2)
    (inColumn R C1)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and

      (clear B)
      (clear Y)
      (clear R)

      (inColumn B C2)
      (inColumn Y C4)
      (inColumn R C1)
    )
  )
))pddl"},
      {"simple_problem_9", R"pddl((define (problem simple_problem_9)
  (:domain blocksworld)
  
  (:objects 
    R Y O - block
    C1 C2 C3 C4 - column
  )
  
  (:init


    (clear R)
    (clear Y)
    (clear O)

    (inColumn R C3)
    (inColumn Y C2)
    (inColumn O C4)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and

      (clear R)
      (clear Y)
      (clear O)

      (inColumn R C4)
      (inColumn Y C1)
      (inColumn O C3)
    )
  )
))pddl"},
      {"simple_problem_10", R"pddl((define (problem simple_problem_10)
  (:domain blocksworld)
  
  (:objects 
    B G P - block
    C1 C2 C3 C4 - column
  )
  
  (:init


    (clear B)
    (clear G)
    (clear P)

    (inColumn B C3)
    (inColumn G C2)
    (inColumn P C1)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on G B)

      (clear G)
      (clear P)

      (inColumn B C1)
      (inColumn G C1)
      (inColumn P C3)
    )
  )
))pddl"},
      {"simple_problem_11", R"pddl((define (problem simple_problem_11)
  (:domain blocksworld)
  
  (:objects 
    Y R O - block
    C1 C2 C3 C4 - column
  )
  
  (:init

    (on R Y)

    (clear R)
    (clear O)

    (inColumn Y C2)
    (inColumn R C2)
    (inColumn O C4)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on O Y)

      (clear R)
      (clear O)

      (inColumn Y C2)
      (inColumn R C4)
      (inColumn O C2)
    )
  )
))pddl"},
      {"simple_problem_12", R"pddl((define (problem simple_problem_12)
  (:domain blocksworld)
  
  (:objects 
    Y P G - block
    C1 C2 C3 C4 - column
  )
  
  (:init


    (clear Y)
    (clear P)
    (clear G)

    (inColumn Y C3)
    (inColumn P C4)
    (inColumn G C2)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and

      (clear Y)
      (clear P)
      (clear G)

      (inColumn Y C2)
      (inColumn P C3)
      (inColumn G C1)
    )
  )
))pddl"},
      {"simple_problem_13", R"pddl((define (problem simple_problem_13)
  (:domain blocksworld)
  
  (:objects 
    O G B - block
    C1 C2 C3 C4 - column
  )
  
  (:init

    (on B G)

    (clear O)
    (clear B)

    (inColumn O C3)
    (inColumn G C2)
    (inColumn B C2)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on B O)

      (clear G)
      (clear B)

      (inColumn O C2)
      (inColumn G C3)
      (inColumn B C2)
    )
  )
))pddl"},
      {"simple_problem_14", R"pddl((define (problem simple_problem_14)
  (:domain blocksworld)
  
  (:objects 
    R P G - block
    C1 C2 C3 C4 - column
  )
  
  (:init

    (on G P)

    (clear R)
    (clear G)

    (inColumn R C1)
    (inColumn P C3)
    (inColumn G C3)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and

      (clear R)
      (clear P)
      (clear G)

      (inColumn R C3)
      (inColumn P C4)
      (inColumn G C2)
    )
  )
))pddl"},
      {"simple_problem_15", R"pddl((define (problem simple_problem_15)
  (:domain blocksworld)
  
  (:objects 
    P O R - block
    C1 C2 C3 C4 - column
  )
  
  (:init

    (on O P)

    (clear O)
    (clear R)

    (inColumn P C3)
    (inColumn O C3)
    (inColumn R C1)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on R O)

      (clear P)
      (clear R)

      (inColumn P C2)
      (inColumn O C3)
      (inColumn R C3)
    )
  )
))pddl"},
      {"simple_problem_16", R"pddl((define (problem simple_problem_16)
  (:domain blocksworld)
  
  (:objects 
    Y G P - block
    C1 C2 C3 C4 - column
  )
  
  (:init


    (clear Y)
    (clear G)
    (clear P)

    (inColumn Y C2)
    (inColumn G C3)
    (inColumn P C1)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and

      (clear Y)
      (clear G)
      (clear P)

      (inColumn Y C4)
      (inColumn G C1)
      (inColumn P C2)
    )
  )
))pddl"},
      {"simple_problem_17", R"pddl((define (problem simple_problem_17)
  (:domain blocksworld)
  
  (:objects 
    G R B - block
    C1 C2 C3 C4 - column
  )
  
  (:init


    (clear G)
    (clear R)
    (clear B)

    (inColumn G C3)
    (inColumn R C4)
    (inColumn B C2)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on B R)

      (clear G)
      (clear B)

      (inColumn G C3)
      (inColumn R C2)
      (inColumn B C2)
    )
  )
))pddl"},
      {"simple_problem_18", R"pddl((define (problem simple_problem_18)
  (:domain blocksworld)
  
  (:objects 
    G B Y - block
    C1 C2 C3 C4 - column
  )
  
  (:init

    (on B G)

    (clear B)
    (clear Y)

    (inColumn G C3)
    (inColumn B C3)
    (inColumn Y C2)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on Y B)

      (clear G)
      (clear Y)

      (inColumn G C2)
      (inColumn B C3)
      (inColumn Y C3)
    )
  )
))pddl"},
      {"simple_problem_19", R"pddl((define (problem simple_problem_19)
  (:domain blocksworld)
  
  (:objects 
    B G O - block
    C1 C2 C3 C4 - column
  )
  
  (:init

    (on O G)

    (clear B)
    (clear O)

    (inColumn B C2)
    (inColumn G C1)
    (inColumn O C1)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on G B)
      (on O G)

      (clear O)

      (inColumn B C4)
      (inColumn G C4)
      (inColumn O C4)
    )
  )
))pddl"},
      {"simple_problem_20", R"pddl((define (problem simple_problem_20)
  (:domain blocksworld)
  
  (:objects 
    G R O - block
    C1 C2 C3 C4 - column
  )
  
  (:init


    (clear G)
    (clear R)
    (clear O)

    (inColumn G C2)
    (inColumn R C1)
    (inColumn O C3)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on O R)

      (clear G)
      (clear O)

      (inColumn G C4)
      (inColumn R C3)
      (inColumn O C3)
    )
  )
))pddl"},
      {"simple_problem_21", R"pddl((define (problem simple_problem_21)
  (:domain blocksworld)
  
  (:objects 
    R Y O - block
    C1 C2 C3 C4 - column
  )
  
  (:init


    (clear R)
    (clear Y)
    (clear O)

    (inColumn R C4)
    (inColumn Y C2)
    (inColumn O C3)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and

      (clear R)
      (clear Y)
      (clear O)

      (inColumn R C2)
      (inColumn Y C3)
      (inColumn O C1)
    )
  )
))pddl"},
      {"simple_problem_22", R"pddl((define (problem simple_problem_22)
  (:domain blocksworld)
  
  (:objects 
    O P Y - block
    C1 C2 C3 C4 - column
  )
  
  (:init


    (clear O)
    (clear P)
    (clear Y)

    (inColumn O C4)
    (inColumn P C3)
    (inColumn Y C2)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and

      (clear O)
      (clear P)
      (clear Y)

      (inColumn O C3)
      (inColumn P C2)
      (inColumn Y C1)
    )
  )
))pddl"},
      {"simple_problem_23", R"pddl((define (problem simple_problem_23)
  (:domain blocksworld)
  
  (:objects 
    B O Y - block
    C1 C2 C3 C4 - column
  )
  
  (:init

    (on O B)

    (clear O)
    (clear Y)

    (inColumn B C1)
    (inColumn O C1)
    (inColumn Y C3)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on Y B)

      (clear O)
      (clear Y)

      (inColumn B C3)
      (inColumn O C4)
      (inColumn Y C3)
    )
  )
))pddl"},
      {"simple_problem_24", R"pddl((define (problem simple_problem_24)
  (:domain blocksworld)
  
  (:objects 
    Y O G - block
    C1 C2 C3 C4 - column
  )
  
  (:init

    (on O Y)

    (clear O)
    (clear G)

    (inColumn Y C2)
    (inColumn O C2)
    (inColumn G C3)

    (rightOf C2 C1)
    (rightOf C3 C2)
    (rightOf C4 C3)

    (leftOf C1 C2)
    (leftOf C2 C3)
    (leftOf C3 C4)
  )
  (:goal
    (and
      (on G Y)

      (clear O)
      (clear G)

      (inColumn Y C2)
      (inColumn O C3)
      (inColumn G C2)
    )
  )
))pddl"},
  };
}

std::vector<NamedProblem> ViplanHouseholdSimpleProblems() {
  return {
      {"cleaning_out_drawers_simple", R"pddl((define (problem cleaning_out_drawers_0)
    (:domain igibson)

    (:objects
     	bowl_1 - movable
    	cabinet_1 - container
    	sink_1 - object
    )
    
    (:init 
        (inside bowl_1 cabinet_1) 
        (not (open cabinet_1))
    )
    
    (:goal 
        (and 
            (ontop bowl_1 sink_1) 
        )
    )
))pddl"},
      {"locking_every_door_simple", R"pddl((define (problem locking_every_door_0)
    (:domain igibson)

    (:objects
     	door_1 door_2 - container
    )
    
    (:init 
        (open door_1) 
        (open door_2) 
    )
    
    (:goal 
        (and 
            (not (open door_1)) 
            (not (open door_2))
        )
    )
)
)pddl"},
      {"locking_every_window_simple", R"pddl((define (problem locking_every_window_0)
    (:domain igibson)

    (:objects
     	window_1 window_2 window_3 - container
    )
    
    (:init 
        (open window_1) 
        (open window_2) 
        (open window_3) 
    )
    
    (:goal 
        (and 
            (not (open window_1)) 
            (not (open window_2)) 
            (not (open window_3)) 
        )
    )
))pddl"},
      {"packing_food_for_work_simple", R"pddl((define (problem packing_food_for_work_0)
    (:domain igibson)

    (:objects
        carton_1 - container
        cabinet_1 - container
        snack_food_1 - movable
    )
    
    (:init 
        (open carton_1)
        (not (open cabinet_1))
        (inside snack_food_1 cabinet_1) 
    )
    
    (:goal 
        (and 
            (inside snack_food_1 carton_1) 
        )
    )
))pddl"},
      {"sorting_books_simple", R"pddl((define (problem sorting_books_0)
    (:domain igibson)

    (:objects
     	hardback_1 - movable
    	table_1 - object
    	shelf_1 - object
    )
    
    (:init 
        (ontop hardback_1 table_1) 
    )
    
    (:goal 
        (and 
            (ontop hardback_1 shelf_1)
        ) 
    )
))pddl"},
  };
}

}  // namespace symbolizer::sim::viplan
