; Ten predicates declared on one line: their order (and so their bits) must still be the
; declaration order q0, q1, ..., q9.
(define (domain oneline)
  (:requirements :strips)
  (:predicates (q0) (q1) (q2) (q3) (q4) (q5) (q6) (q7) (q8) (q9))
  (:action finish
    :parameters ()
    :precondition (and (q0) (q1) (q2) (q3) (q4) (q5) (q6) (q7) (q8))
    :effect (q9)))
