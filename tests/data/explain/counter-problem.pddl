(define (problem counter-1)
  (:domain counter)
  (:init)
  (:goal (g)))
