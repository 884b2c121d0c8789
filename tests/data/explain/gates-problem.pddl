(define (problem gates-1)
  (:domain gates)
  (:init (ready))
  (:goal (g)))
