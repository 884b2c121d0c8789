; SEMANTICS.md §5: resolution is not additive under the noop semantics.
(define (domain additivity)
  (:requirements :strips)
  (:predicates (p1) (p2) (g))
  (:action a
    :parameters ()
    :precondition (p1)
    :effect (g))
  (:action b
    :parameters ()
    :precondition (p2)
    :effect (g)))
