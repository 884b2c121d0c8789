; neither p1 nor p2 holds initially
(define (problem additivity-1)
  (:domain additivity)
  (:init)
  (:goal (g)))
