; SEMANTICS.md §7's counting rules for model updates, one case per rule.
(define (domain count)
  (:requirements :adl :typing)
  (:types passenger)
  (:predicates (served ?p - passenger) (boarded ?p - passenger) (lift))
  (:action board
    :parameters (?x - passenger)
    :precondition (and (lift)
                       (imply (boarded ?x) (lift))
                       (or (not (served ?x)) (forall (?p - passenger) (served ?p)))
                       (forall (?q - passenger) (served ?q)))
    :effect (and (boarded ?x)
                 (when (and (lift) (not (served ?x))) (served ?x))
                 (forall (?p - passenger) (when (boarded ?p) (not (boarded ?p)))))))
