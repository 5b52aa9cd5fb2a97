; Three cargos, one plane, three airports: a single plane makes the task fragile.
(define (problem air-cargo-p03-one-plane)
  (:domain air-cargo)
  (:objects p1 - plane
            c1 c2 c3 - cargo
            sfo jfk phx - airport)
  (:init (at c1 sfo) (at c2 jfk) (at c3 phx) (at p1 sfo))
  (:goal (and (at c1 jfk) (at c2 phx) (at c3 sfo))))
