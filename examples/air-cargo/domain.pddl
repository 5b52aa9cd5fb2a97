; Air cargo transportation (the paper's Appendix A): planes fly cargo between airports.
(define (domain air-cargo)
  (:requirements :strips :typing)
  (:types cargo plane airport)
  (:predicates (at ?x - (either cargo plane) ?a - airport)
               (in ?c - cargo ?p - plane))
  (:action load
    :parameters (?c - cargo ?p - plane ?a - airport)
    :precondition (and (at ?c ?a) (at ?p ?a))
    :effect (and (in ?c ?p) (not (at ?c ?a))))
  (:action unload
    :parameters (?c - cargo ?p - plane ?a - airport)
    :precondition (and (in ?c ?p) (at ?p ?a))
    :effect (and (at ?c ?a) (not (in ?c ?p))))
  (:action fly
    :parameters (?p - plane ?from - airport ?to - airport)
    :precondition (at ?p ?from)
    :effect (and (at ?p ?to) (not (at ?p ?from)))))
