; Four cargos, three planes, four airports.
(define (problem air-cargo-p04)
  (:domain air-cargo)
  (:objects p1 p2 p3 - plane
            c1 c2 c3 c4 - cargo
            sfo jfk phx phl - airport)
  (:init (at c1 sfo) (at c2 jfk) (at c3 phx) (at c4 phl)
         (at p1 sfo) (at p2 jfk) (at p3 phx))
  (:goal (and (at c1 jfk) (at c2 phx) (at c3 phl) (at c4 sfo))))
