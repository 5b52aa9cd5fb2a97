; The paper's two-cargo task: swap c1 (at SFO) and c2 (at JFK) with two planes.
(define (problem air-cargo-p02)
  (:domain air-cargo)
  (:objects p1 p2 - plane
            c1 c2 - cargo
            sfo jfk - airport)
  (:init (at c1 sfo) (at c2 jfk) (at p1 sfo) (at p2 jfk))
  (:goal (and (at c1 jfk) (at c2 sfo))))
