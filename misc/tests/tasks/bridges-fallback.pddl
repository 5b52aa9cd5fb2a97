; The optimum is 3: bridges b1 (a-b) and b3 (b-c), then the road c-g. Without c-g the detour c-h-i-g
; costs 5, the dearest single removal. Without b1 or b3 the agent crosses b2 to x and walks x-v-c (4);
; removing b2 too leaves no plan, but removing the walk x-v instead leaves only the long way from x
; (x-j-k-l-m-n-c): 8, the best pair.
(define (problem bridges-fallback)
  (:domain bridges)
  (:objects a b c g h i x v j k l m n - location b1 b2 b3 - bridge)
  (:init (at a)
         (spans a b b1) (spans b c b3) (road c g) (road c h) (road h i) (road i g)
         (spans a x b2) (road x v) (road v c)
         (road x j) (road j k) (road k l) (road l m) (road m n) (road n c))
  (:goal (at g)))
