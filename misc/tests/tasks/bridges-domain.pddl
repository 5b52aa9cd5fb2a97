; Two bridges from a to b (interchangeable), two detours from b to c, and a long way round from a to c.
(define (domain bridges)
  (:requirements :strips :typing)
  (:types location bridge)
  (:predicates (at ?l - location) (road ?from ?to - location) (spans ?from ?to - location ?b - bridge))
  (:action cross
    :parameters (?from ?to - location ?b - bridge)
    :precondition (and (at ?from) (spans ?from ?to ?b))
    :effect (and (at ?to) (not (at ?from))))
  (:action walk
    :parameters (?from ?to - location)
    :precondition (and (at ?from) (road ?from ?to))
    :effect (and (at ?to) (not (at ?from)))))
