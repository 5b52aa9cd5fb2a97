; Six cargos, three planes, five airports; two cargos share a destination.
(define (problem air-cargo-p06)
  (:domain air-cargo)
  (:objects p1 p2 p3 - plane
            c1 c2 c3 c4 c5 c6 - cargo
            sfo jfk phx phl las - airport)
  (:init (at c1 sfo) (at c2 jfk) (at c3 phx) (at c4 phl) (at c5 las) (at c6 sfo)
         (at p1 sfo) (at p2 phl) (at p3 las))
  (:goal (and (at c1 las) (at c2 sfo) (at c3 jfk) (at c4 phx) (at c5 phl) (at c6 jfk))))
