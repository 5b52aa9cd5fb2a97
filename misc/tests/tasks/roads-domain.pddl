; A road map for fact units (unit=fact): (connected ?from ?to), (road-length) and (truck ?t) are static.
(define (domain roads)
  (:requirements :strips :action-costs)
  (:predicates (truck ?t) (at ?t ?l) (connected ?from ?to) (visited ?l))
  (:functions (road-length ?from ?to) (total-cost))
  (:action drive
    :parameters (?t ?from ?to)
    :precondition (and (truck ?t) (at ?t ?from) (connected ?from ?to))
    :effect (and (at ?t ?to) (not (at ?t ?from)) (visited ?to)
                 (increase (total-cost) (road-length ?from ?to)))))
