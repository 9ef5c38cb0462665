(define (domain kitchen)
  (:requirements :strips :typing)
  (:types surface vessel - place food lid - item)
  (:predicates (on ?i - item ?s - surface) (in ?i - item ?v - vessel) (holding ?i - item)
               (handempty) (open ?v - vessel) (closed ?v - vessel) (lidof ?l - lid ?v - vessel))
  (:action pick
    :parameters (?i - item ?s - surface)
    :precondition (and (on ?i ?s) (handempty))
    :effect (and (holding ?i) (not (on ?i ?s)) (not (handempty))))
  (:action pick-from
    :parameters (?f - food ?v - vessel)
    :precondition (and (in ?f ?v) (open ?v) (handempty))
    :effect (and (holding ?f) (not (in ?f ?v)) (not (handempty))))
  (:action place
    :parameters (?i - item ?s - surface)
    :precondition (holding ?i)
    :effect (and (on ?i ?s) (handempty) (not (holding ?i))))
  (:action place-in
    :parameters (?f - food ?v - vessel)
    :precondition (and (holding ?f) (open ?v))
    :effect (and (in ?f ?v) (handempty) (not (holding ?f))))
  (:action open
    :parameters (?l - lid ?v - vessel)
    :precondition (and (lidof ?l ?v) (closed ?v) (handempty))
    :effect (and (open ?v) (not (closed ?v)) (holding ?l) (not (handempty))))
  (:action close
    :parameters (?l - lid ?v - vessel)
    :precondition (and (lidof ?l ?v) (open ?v) (holding ?l))
    :effect (and (closed ?v) (not (open ?v)) (handempty) (not (holding ?l)))))
