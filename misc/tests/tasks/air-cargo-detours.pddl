; (test task, air-cargo domain of examples/) One cargo, three planes: every removal forces a detour, and cutting the cargo off needs three.
(define (problem air-cargo-p05-detours)
  (:domain air-cargo)
  (:objects p1 p2 p3 - plane
            c1 - cargo
            sfo jfk phx - airport)
  (:init (at c1 sfo) (at p1 sfo) (at p2 phx) (at p3 jfk))
  (:goal (and (at c1 jfk))))
