; Two legs of three interchangeable two-step walks (s to m, m to a), then two interchangeable bridges
; from a to b, and a long way round from a to b. The optimum is 5; no single removal raises it, nor
; does a pair of walks (a third way is left); without both bridges: 8 (a-d-e-h-b). The walks come
; first on every plan, so the bridges rank after the best three candidates.
(define (problem bridges-late)
  (:domain bridges)
  (:objects s p1 q1 r1 m p2 q2 r2 a b d e h - location b1 b2 - bridge)
  (:init (at s)
         (road s p1) (road p1 m) (road s q1) (road q1 m) (road s r1) (road r1 m)
         (road m p2) (road p2 a) (road m q2) (road q2 a) (road m r2) (road r2 a)
         (spans a b b1) (spans a b b2)
         (road a d) (road d e) (road e h) (road h b))
  (:goal (at b)))
