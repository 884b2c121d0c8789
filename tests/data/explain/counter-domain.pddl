; SEMANTICS.md section 5: resolution is not additive under noop.
; a needs p1, b needs p2, both add g; the foil <a, b> is refuted only by revealing p1 and p2.
(define (domain counter)
  (:requirements :strips)
  (:predicates
    (p1)
    (p2)
    (g))
  (:action a
    :parameters ()
    :precondition (p1)
    :effect (g))
  (:action b
    :parameters ()
    :precondition (p2)
    :effect (g)))
