; The optimum is 2 (a bridge, then b-c). Without b-c: 3 (by f or g). Without one bridge: 2 (the other).
; Without both bridges: 5 (a-d-e-h-i-c), the best pair; greedy removal takes b-c first (+1) and then
; finds nothing more.
(define (problem bridges-1)
  (:domain bridges)
  (:objects a b c d e f g h i - location b1 b2 - bridge)
  (:init (at a) (spans a b b1) (spans a b b2)
         (road b c) (road b f) (road f c) (road b g) (road g c)
         (road a d) (road d e) (road e h) (road h i) (road i c))
  (:goal (at c)))
