(define (problem oneline-1)
  (:domain oneline)
  (:init)
  (:goal (q9)))
